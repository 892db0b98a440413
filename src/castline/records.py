"""Records: castline's dataclasses, with one shared equality, hash, text and immutability.

For each class it decorates, :func:`dataclasses.dataclass` writes the source of
every method it adds and compiles it when the class is made, at every start of
the process: six compilations for a frozen class (``__init__``, ``__eq__``,
``__hash__``, ``__repr__``, ``__setattr__``, ``__delattr__``), about 1 ms each
class here, so the 35 classes a render imports took a third of castline's
import time.  :func:`record` lets dataclasses compile only ``__init__``, the one
method whose signature is the class's own, and gives every record the same few
functions for the rest, reading the class's field names from tuples made once.
They behave as dataclasses' own: equal when of the same class with equal
compared fields, hashed on those fields when frozen (unhashable when not),
shown as ``Name(field=value, ...)``, and an ``__eq__``, ``__hash__`` or
``__repr__`` the class defines itself is kept.  A frozen record's fields are
set once (by ``__init__``): assigning a field already set, or any attribute
that is no field, and deleting any, raise :class:`dataclasses.FrozenInstanceError`.
"""

from dataclasses import FrozenInstanceError, dataclass, fields
from typing import dataclass_transform


@dataclass_transform(frozen_default=True)
def record(cls=None, *, frozen=True):
    """Make ``cls`` a dataclass with the shared methods; ``@record`` or ``@record(frozen=False)``.

    Parameters
    ----------
    cls : type, optional
        The class, when used as ``@record``.
    frozen : bool
        Whether fields are set once, by ``__init__`` (the default), and the record hashable.

    Returns
    -------
    type, or a decorator when ``cls`` is not given.
    """
    if cls is None:
        return lambda cls: _make(cls, frozen)
    return _make(cls, frozen)


def _make(cls, frozen):
    own = dict(vars(cls))  # what the class defines itself stays, as dataclasses keeps it
    cls = dataclass(cls, eq=False, repr=False)
    cls.__record_compared__ = tuple(f.name for f in fields(cls) if f.compare)
    cls.__record_shown__ = tuple(f.name for f in fields(cls) if f.repr)
    for name, method in (("__eq__", _equal), ("__repr__", _text)):
        if name not in own:
            setattr(cls, name, method)
    if own.get("__hash__") is None:  # not defined, or None because the class defines __eq__ alone
        cls.__hash__ = _hash if frozen else None
    if frozen:
        cls.__setattr__, cls.__delattr__ = _set_once, _refuse_delete
    return cls


def _compared(item):
    return tuple(getattr(item, name) for name in item.__record_compared__)


def _equal(self, other):
    if other.__class__ is not self.__class__:
        return NotImplemented
    return _compared(self) == _compared(other)


def _hash(self):
    return hash(_compared(self))


def _text(self):
    shown = ", ".join(f"{name}={getattr(self, name)!r}" for name in self.__record_shown__)
    return f"{self.__class__.__qualname__}({shown})"


def _set_once(self, name, value):
    if name in self.__dict__ or name not in self.__dataclass_fields__:
        raise FrozenInstanceError(f"cannot assign to field {name!r}")
    object.__setattr__(self, name, value)


def _refuse_delete(self, name):
    raise FrozenInstanceError(f"cannot delete field {name!r}")
