"""Navigation on top of the planners: what a controller sees (:mod:`.state`), the thesis's
via-point navigator (:mod:`.navigator`), the compared controllers (:mod:`.controllers`), the seeded
test sets (:mod:`.scenarios`) and the evaluation figures (:mod:`.figures`). The command line is
``python -m sacnav.evaluate``; see ``docs/evaluation.md``."""
