"""castline.records: records behave as the dataclasses they replace, and compile only ``__init__``."""

import dataclasses
import pickle
import re
from dataclasses import field
from pathlib import Path

import pytest

import castline
from castline.records import record

SOURCE = Path(castline.__file__).parent


@record
class Stored:
    """A frozen record pickle can find by name."""

    a: int
    b: tuple


def twins(frozen):
    """The same class made by dataclasses and by record."""
    def body():
        return {"__annotations__": {"a": int, "b": tuple, "hidden": float, "loose": dict},
                "b": (), "hidden": field(default=0.5, repr=False), "loose": field(default=None, compare=False)}
    made = dataclasses.dataclass(type("Point", (), body()), frozen=frozen)
    ours = record(type("Point", (), body()), frozen=frozen)
    return made, ours


@pytest.mark.parametrize("frozen", [True, False])
def test_01_same_equality_hash_and_text_as_dataclasses(frozen):
    made, ours = twins(frozen)
    pairs = [((1, (2, 3)), (1, (2, 3))), ((1, (2,)), (1, (3,))), ((1, ()), (2, ()))]
    for (a1, b1), (a2, b2) in pairs:
        assert (ours(a1, b1) == ours(a2, b2)) == (made(a1, b1) == made(a2, b2))
        assert (ours(a1, b1) != ours(a2, b2)) == (made(a1, b1) != made(a2, b2))
    # a field with compare=False is left out of equality and hash; repr=False out of the text
    assert ours(1, (), loose={"x": 1}) == ours(1, (), loose={"y": 2})
    assert repr(ours(1, (2,), 0.25)) == repr(made(1, (2,), 0.25)) == "Point(a=1, b=(2,), loose=None)"
    assert ours(1) != made(1) and (ours(1) == 1) is False  # other classes are never equal
    if frozen:
        assert hash(ours(1, (2, 3))) == hash(made(1, (2, 3))) == hash(ours(1, (2, 3), loose={}))
        assert hash(ours(1, (2,))) != hash(ours(1, (3,)))
    else:
        with pytest.raises(TypeError):
            hash(ours(1))


def test_02_frozen_fields_set_once_by_init_only():
    _, ours = twins(True)
    point = ours(1, (2,))
    for name, value in (("a", 5), ("hidden", 1.0), ("new", 3)):
        with pytest.raises(dataclasses.FrozenInstanceError):
            setattr(point, name, value)
    with pytest.raises(dataclasses.FrozenInstanceError):
        del point.a
    assert (point.a, point.b, point.hidden) == (1, (2,), 0.5)
    assert dataclasses.replace(point, a=7) == ours(7, (2,))
    copied = pickle.loads(pickle.dumps(Stored(1, (2,))))
    assert copied == Stored(1, (2,)) and type(copied) is Stored and hash(copied) == hash(Stored(1, (2,)))


def test_03_mutable_records_assign():
    _, ours = twins(False)
    point = ours(1)
    point.b = (4,)
    del point.a
    assert point.b == (4,) and not hasattr(point, "a")


def test_04_every_castline_dataclass_is_a_record():
    """A plain ``@dataclass`` would compile its six methods at every start again."""
    plain = [f"{path.relative_to(SOURCE)}:{number}" for path in sorted(SOURCE.rglob("*.py")) if path.name != "records.py"
             for number, line in enumerate(path.read_text().splitlines(), 1) if re.match(r"\s*@(dataclasses\.)?dataclass\b", line)]
    assert plain == []
    from castline.scene import Scene

    assert Scene.__eq__.__module__ == "castline.records" and "__init__" in vars(Scene)


def test_05_methods_a_class_defines_itself_are_kept():
    """As dataclasses keeps them: castline.shading.environment_response compares its arrays by a key."""
    from castline.shading.environment_response import EnvironmentResponse

    @record
    class Keyed:
        values: list

        def __eq__(self, other):
            return isinstance(other, Keyed) and sorted(self.values) == sorted(other.values)

        def __hash__(self):
            return hash(tuple(sorted(self.values)))

        def __repr__(self):
            return "Keyed(...)"

    assert Keyed([2, 1]) == Keyed([1, 2]) and hash(Keyed([2, 1])) == hash(Keyed([1, 2]))
    assert repr(Keyed([1])) == "Keyed(...)"
    assert EnvironmentResponse() == EnvironmentResponse() and len({EnvironmentResponse(), EnvironmentResponse()}) == 1

