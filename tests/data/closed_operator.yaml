# Every valve closed throughout (test data): the linkage is held by its oil alone.
name: valves_closed
levers: {}
