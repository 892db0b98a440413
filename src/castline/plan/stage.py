"""One stage of the render plan: its name, whether it runs, and why (or why not)."""

from castline.records import record


@record
class Stage:
    """A stage of :class:`castline.plan.build.Plan`, as ``castline plan`` prints it."""

    name: str
    runs: bool
    why: str
