"""Material parameters: how a model declares its scene keys, ranges and table columns.

Each model module lists its ``PARAMETERS``; the scene reader reads, checks and
clamps them, and :func:`pack` lays them out as the model's row of the
material table (numbers only: a choice is stored as its index).
"""

import numpy as np

from castline.records import record

ROW_WIDTH = 16  # parameter columns of the material table: the widest model's row fits


@record
class Parameter:
    """One scene key of a model.

    Attributes
    ----------
    name : str
    size : int
        1 (a number) or 3 (an RGB triple).
    default : float or tuple or str
    low, high : float
        The valid range; values outside are clamped with a warning.  ``high``
        is ``inf`` for unbounded parameters.
    choices : tuple of str
        For string parameters: the allowed values, stored as their index.
    """

    name: str
    size: int
    default: object
    low: float = 0.0
    high: float = 1.0
    choices: tuple = ()


def columns(parameters):
    """First table column of each parameter: dict name -> int."""
    out, column = {}, 0
    for p in parameters:
        out[p.name] = column
        column += p.size
    return out


def pack(parameters, values):
    """The (ROW_WIDTH,) float64 table row of ``values`` (dict name -> number, (3,) array or choice)."""
    row = np.zeros(ROW_WIDTH)
    for p, start in zip(parameters, columns(parameters).values()):
        value = values[p.name]
        row[start:start + p.size] = p.choices.index(value) if p.choices else value
    return row
