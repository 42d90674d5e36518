"""The one base of every config schema: unknown keys are errors, models are immutable."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict


class Strict(BaseModel):
    """A config section: extra keys rejected (with a close-match suggestion from the loader),
    frozen after validation."""

    model_config = ConfigDict(extra="forbid", frozen=True)
