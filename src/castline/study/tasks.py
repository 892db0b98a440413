"""A study's unit of work: a task, named by the content hash of everything its result depends on."""

import hashlib
import json
from importlib.metadata import version

from castline.records import record


@record
class Task:
    """One independent piece of a study.

    Attributes
    ----------
    key : str
        The content hash (:func:`task_key`); a row on disk with this key is this task's result.
    label : str
        How a person names the task (progress, failures).
    payload : object
        What the task function receives (picklable: it travels to other processes and machines).
    """

    key: str
    label: str
    payload: object


def task_key(description):
    """SHA-256 hex digest (24 digits) of ``description`` (JSON values) and castline's version."""
    text = json.dumps([version("castline"), description], sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:24]
