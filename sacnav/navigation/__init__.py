"""Navigation on top of the planners: what a controller sees (:mod:`.state`), the thesis's
via-point navigator (:mod:`.navigator`), the compared controllers (:mod:`.controllers`), the seeded
test sets (:mod:`.scenarios`), the benchmark that runs them (:mod:`.evaluation`), its metrics
(:mod:`.metrics`) and figures (:mod:`.figures`). The command line is ``python -m sacnav.evaluate``;
see ``docs/evaluation.md``."""
