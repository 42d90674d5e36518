"""The command-line interface (typer): every command is registered here, in the order
``loadcalc --help`` lists them (docs/cli.md). Only this package prints to the console; every
user error ends as one line per problem on stderr and exit code 2, never a traceback.

Role: the console and the command line.
May import: api, report, sweep, gate, export, store, pipeline, loads, statics, simulation,
analysis, numeric, mechanics, config, physics, core.
"""

from loadcalc.cli import (
    commands,
    envelope,
    listing,
    return_level,
    schema,
    sensitivity,
    statics,
    workflow,
)
from loadcalc.cli.common import app

for command in (commands.validate, commands.kinematics, commands.run):
    app.command()(command)
app.command("list")(listing.list_command)
app.command()(schema.schema)
for command in (statics.breakout, statics.tipping, statics.loadcases):
    app.command()(command)
for command in (workflow.sweep, workflow.compare, workflow.export, workflow.report):
    app.command()(command)
app.command()(sensitivity.sensitivity)
app.command()(envelope.envelope)
app.command("return-level")(return_level.return_level)

__all__ = ["app"]
