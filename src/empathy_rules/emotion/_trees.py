"""Decision trees over named input features (paper 001, Figures 2 and 3).

A tree is data: split nodes compare one feature against threshold bands (or a set of
categories) and leaves emit ``(f_friend, f_foe)``. Siblings are tried in the order written and
the first that matches wins; ``else`` catches the rest. A compiled tree evaluates one feature
record through plain Python closures and a batch of records through numpy threshold arrays.
"""

from __future__ import annotations

import bisect
import functools
import itertools
import math
import numbers
import sys
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace
from types import MappingProxyType
from typing import TYPE_CHECKING, Any, Literal, TypeAlias, TypeVar

from empathy_rules._lazy import LazyModule
from empathy_rules.diagnostics import SourceLocation
from empathy_rules.errors import InputError

if TYPE_CHECKING:
    import numpy as np
    import numpy.typing as npt
else:
    np = LazyModule("numpy", globals(), "np")  # compiling trees needs no numpy; running them does

__all__ = [
    "Band",
    "Branch",
    "Categories",
    "DecisionTree",
    "FeatureDomain",
    "FeatureValue",
    "Leaf",
    "Node",
    "Split",
]

FeatureValue: TypeAlias = float | int | bool | str
"""A feature a tree can read: a number (bool counts as 0/1) or a category name."""

FloatArray: TypeAlias = "npt.NDArray[np.float64]"
BoolArray: TypeAlias = "npt.NDArray[np.bool_]"


@dataclass(frozen=True)
class Band:
    """A numeric interval: ``lower < x`` (or ``<=`` when ``lower_closed``) and likewise above."""

    lower: float = -math.inf
    upper: float = math.inf
    lower_closed: bool = False
    upper_closed: bool = False

    def __post_init__(self) -> None:
        if math.isnan(self.lower) or math.isnan(self.upper):
            raise InputError("a band bound is NaN")
        if not self.lower < self.upper and not (
            self.lower == self.upper and self.lower_closed and self.upper_closed
        ):
            raise InputError(f"band {self} is empty: its lower bound is not below its upper bound")

    def contains(self, x: float) -> bool:
        """True when ``x`` lies in the band."""
        low = x >= self.lower if self.lower_closed else x > self.lower
        high = x <= self.upper if self.upper_closed else x < self.upper
        return low and high

    def mask(self, x: FloatArray) -> BoolArray:
        """Elementwise :meth:`contains` (an infinite bound costs no comparison)."""
        low: BoolArray | None = None
        if self.lower != -math.inf:
            low = x >= self.lower if self.lower_closed else x > self.lower
        if self.upper == math.inf:
            return low if low is not None else np.ones(x.shape, dtype=np.bool_)
        high: BoolArray = x <= self.upper if self.upper_closed else x < self.upper
        if low is None:
            return high
        low &= high
        return low

    def intersection(self, other: Band) -> Band | None:
        """The common part of two bands, or None when they share no value."""
        if (self.lower, not self.lower_closed) >= (other.lower, not other.lower_closed):
            lower, lower_closed = self.lower, self.lower_closed
        else:
            lower, lower_closed = other.lower, other.lower_closed
        if (self.upper, self.upper_closed) <= (other.upper, other.upper_closed):
            upper, upper_closed = self.upper, self.upper_closed
        else:
            upper, upper_closed = other.upper, other.upper_closed
        if lower < upper or (lower == upper and lower_closed and upper_closed):
            return Band(lower, upper, lower_closed, upper_closed)
        return None

    def __str__(self) -> str:
        left = "[" if self.lower_closed else "("
        right = "]" if self.upper_closed else ")"
        return f"{left}{_num(self.lower)}, {_num(self.upper)}{right}"


def _num(x: float) -> str:
    if math.isinf(x):
        return "-inf" if x < 0 else "inf"
    return f"{x:g}"


@dataclass(frozen=True)
class Categories:
    """A categorical test: the feature equals one of ``values``."""

    values: tuple[str | bool | int, ...]

    def __str__(self) -> str:
        return "{" + ", ".join(repr(v) for v in self.values) + "}"


@dataclass(frozen=True)
class Leaf:
    """An outcome: the inputs ``f_friend`` and ``f_foe`` of the state update, each in [0, 1]."""

    friend: float
    foe: float
    location: SourceLocation | None = field(default=None, compare=False)

    def __post_init__(self) -> None:
        for name, value in (("friend", self.friend), ("foe", self.foe)):
            if not (isinstance(value, int | float) and 0.0 <= value <= 1.0):
                raise InputError(f"leaf `{name}` must be a number in [0, 1], got {value!r}")


@dataclass(frozen=True)
class Branch:
    """One sibling of a split: a test and the node reached when it holds."""

    test: Band | Categories
    then: Node
    location: SourceLocation | None = field(default=None, compare=False)


@dataclass(frozen=True)
class Split:
    """Test one feature against each branch in order; ``otherwise`` when none holds."""

    feature: str
    branches: tuple[Branch, ...]
    otherwise: Node
    location: SourceLocation | None = field(default=None, compare=False)

    @property
    def numeric(self) -> bool:
        """True when the branches compare numbers (bands), False for categories."""
        return all(isinstance(b.test, Band) for b in self.branches)


Node: TypeAlias = Leaf | Split
"""A tree node."""

FeatureType: TypeAlias = Literal["number", "flag"]
"""``number``: a real number, never a bool; ``flag``: a bool or a number in [0, 1]."""


@dataclass(frozen=True)
class FeatureDomain:
    """The values one input feature may take: an entry of the feature vocabulary (data).

    ``type="number"``: a real number in ``[lower, upper]`` (a bool is refused: ``True`` is
    not a pitch variance). ``type="flag"``: a bool (read as 0 or 1) or a number in [0, 1],
    such as ``facing``. A feature without a domain is read as any finite number, a bool as
    0 or 1 (the tree alone cannot know what the feature means).
    """

    type: FeatureType = "number"
    lower: float = -math.inf
    upper: float = math.inf
    description: str = ""
    location: SourceLocation | None = field(default=None, compare=False)

    def __post_init__(self) -> None:
        if self.type not in ("number", "flag"):
            raise InputError(f"a feature type is `number` or `flag`, not {self.type!r}")
        for bound in (self.lower, self.upper):
            if isinstance(bound, bool) or not isinstance(bound, int | float) or math.isnan(bound):
                raise InputError(f"a feature range bound must be a number, got {bound!r}")
        if self.type == "flag":
            if (self.lower, self.upper) not in ((-math.inf, math.inf), (0, 1)):
                raise InputError("a `flag` feature lies in [0, 1]; give it no `min` or `max`")
            object.__setattr__(self, "lower", 0.0)
            object.__setattr__(self, "upper", 1.0)
        if not self.lower <= self.upper:
            raise InputError(
                f"feature range is empty: `min` {self.lower:g} is above `max` {self.upper:g}"
            )
        object.__setattr__(self, "lower", float(self.lower))
        object.__setattr__(self, "upper", float(self.upper))

    @property
    def flag(self) -> bool:
        """True when the feature takes a bool (read as 0 or 1)."""
        return self.type == "flag"

    def check(self, value: object, *, feature: str, tree: str) -> float:
        """``value`` as a float when this domain admits it (a number, a bool only for a flag;
        finite, inside the range), else an InputError naming ``feature`` and ``tree``."""
        return _check_number(tree, feature, value, self)

    def check_split(self, split: Split, *, tree: str) -> None:
        """Raise unless ``split`` compares this feature with bands: it is a number or a flag,
        never a category."""
        if not split.numeric:
            raise InputError(
                f"tree `{tree}` compares feature `{split.feature}` as a category, but the "
                f"feature vocabulary declares it a {self.type}"
            )

    def __str__(self) -> str:
        left = "(" if self.lower == -math.inf else "["
        right = ")" if self.upper == math.inf else "]"
        return f"{left}{_num(self.lower)}, {_num(self.upper)}{right}"


_FMAX = sys.float_info.max  # numpy's float64 maximum
SEARCH_UP_TO = 2048
"""Batches up to this size look their leaves up in the region table (a binary search costs
less than several masks while numpy's per-call overhead dominates); larger ones route with
masks (an elementwise comparison is cheaper than a binary search per value)."""
_MAX_CELLS = 4096
"""The largest region table a tree precomputes for batches (else it routes with masks)."""
_FLAG_ONLY = (
    "only a feature the vocabulary declares `type: flag` (such as `facing`) takes true/false"
)
_T = TypeVar("_T")
_Evaluator = Callable[[Mapping[str, Any]], tuple[float, float]]
_Check: TypeAlias = tuple[str, bool, Any, FeatureDomain | None, float, float]
"""Per feature: name, numeric?, default, domain, lower and upper bound (the hot path's)."""


def _compile_node(node: Node) -> _Evaluator:
    """A closure evaluating ``node`` on already validated feature values."""
    if isinstance(node, Leaf):
        out = (float(node.friend), float(node.foe))
        return lambda _values: out
    name = node.feature
    tests = tuple(b.test for b in node.branches)
    children = tuple(_compile_node(b.then) for b in node.branches)
    otherwise = _compile_node(node.otherwise)
    if node.numeric:
        bands = tuple(
            (t.lower, t.lower_closed, t.upper, t.upper_closed, child)
            for t, child in zip(tests, children, strict=True)
            if isinstance(t, Band)
        )

        def numeric(values: Mapping[str, Any]) -> tuple[float, float]:
            x = values[name]
            for lo, lo_closed, hi, hi_closed, child in bands:
                if (x >= lo if lo_closed else x > lo) and (x <= hi if hi_closed else x < hi):
                    return child(values)
            return otherwise(values)

        return numeric
    sets = tuple(
        (frozenset(t.values), child)
        for t, child in zip(tests, children, strict=True)
        if isinstance(t, Categories)
    )

    def categorical(values: Mapping[str, Any]) -> tuple[float, float]:
        x = values[name]
        for allowed, child in sets:
            if x in allowed:
                return child(values)
        return otherwise(values)

    return categorical


def _walk(node: Node) -> list[Split]:
    if isinstance(node, Leaf):
        return []
    found = [node]
    for branch in node.branches:
        found.extend(_walk(branch.then))
    found.extend(_walk(node.otherwise))
    return found


def _check_number(
    tree: str, name: str, value: object, domain: FeatureDomain | None = None
) -> float:
    """``value`` as a float, or an InputError naming the feature (type, NaN, range)."""
    if isinstance(value, bool) or _numpy_instance(value, "bool_"):
        if domain is not None and not domain.flag:
            raise InputError(
                f"feature `{name}` (tree `{tree}`) must be a number, got bool {value!r}: "
                + _FLAG_ONLY
            )
        return 1.0 if value else 0.0
    if isinstance(value, numbers.Real):
        x = float(value)
        if not math.isfinite(x):
            raise InputError(f"feature `{name}` (tree `{tree}`) is {x}: features must be finite")
        if domain is not None and not domain.lower <= x <= domain.upper:
            raise InputError(_outside(tree, name, x, domain))
        return x
    raise InputError(
        f"feature `{name}` (tree `{tree}`) must be a number, got {type(value).__name__} {value!r}"
    )


def _numpy_instance(value: object, *names: str) -> bool:
    """Whether ``value`` is one of numpy's scalar types ``names`` (none can exist before numpy
    is imported, so this never imports it)."""
    numpy = sys.modules.get("numpy")
    return numpy is not None and isinstance(value, tuple(getattr(numpy, n) for n in names))


def _outside(tree: str, name: str, x: float, domain: FeatureDomain) -> str:
    kind = "a flag" if domain.flag else "a number"
    return (
        f"feature `{name}` (tree `{tree}`) is {x:g}, outside its range {domain} "
        f"({kind} in the feature vocabulary)"
    )


def _agent(agents: npt.NDArray[Any] | None, i: int) -> int:
    return i if agents is None else int(agents[i])


def _missing(name: str, tree: str, where: str) -> InputError:
    return InputError(
        f"feature `{name}` is missing from {where} and tree `{tree}` declares no default for it"
    )


def _each_agent(
    tree: str,
    name: str,
    arr: npt.NDArray[Any],
    default: Any,
    agents: npt.NDArray[Any] | None,
    check: Callable[[object], _T],
) -> list[_T]:
    """``check`` of each item of an object array (None takes ``default``); errors name the agent."""
    values: list[_T] = []
    for i, item in enumerate(arr.tolist()):
        if item is None:
            if default is None:
                raise _missing(name, tree, f"the batch for agent {_agent(agents, i)}")
            item = default  # noqa: PLW2901
        try:
            values.append(check(item))
        except InputError as exc:
            raise InputError(f"agent {_agent(agents, i)}: {exc}") from None
    return values


def _check_category(tree: str, name: str, value: object) -> str | bool | int:
    if isinstance(value, str | bool | int):
        return value
    if _numpy_instance(value, "bool_", "integer", "str_"):
        scalar: Any = value
        converted: str | bool | int = scalar.item()
        return converted
    raise InputError(
        f"feature `{name}` (tree `{tree}`) must be a category name, "
        f"got {type(value).__name__} {value!r}"
    )


@dataclass(frozen=True)
class DecisionTree:
    """A named decision tree mapping a feature record to ``(f_friend, f_foe)``.

    ``defaults`` gives values for features a record may lack (or report as None); any other
    missing feature is an :class:`InputError`. ``domains`` (the feature vocabulary, see
    :class:`FeatureDomain`) says which values each numeric feature may take; a rule set
    attaches its vocabulary to every tree (:meth:`with_domains`).
    """

    name: str
    root: Node
    defaults: Mapping[str, FeatureValue] = field(default_factory=dict)
    description: str = ""
    location: SourceLocation | None = field(default=None, compare=False)
    domains: Mapping[str, FeatureDomain] = field(default_factory=dict)
    numeric_features: frozenset[str] = field(init=False, compare=False)
    categorical_features: frozenset[str] = field(init=False, compare=False)
    _fn: _Evaluator = field(init=False, compare=False, repr=False)
    _checks: tuple[_Check, ...] = field(init=False, compare=False, repr=False)
    _table: _RegionTable | None = field(init=False, compare=False, repr=False)
    _plan: tuple[tuple[Any, ...], ...] = field(init=False, compare=False, repr=False)

    def __post_init__(self) -> None:
        splits = _walk(self.root)
        numeric = frozenset(s.feature for s in splits if s.numeric)
        categorical = frozenset(s.feature for s in splits if not s.numeric)
        both = numeric & categorical
        if both:
            raise InputError(
                f"tree `{self.name}` compares feature `{sorted(both)[0]}` both as a number "
                "and as a category"
            )
        domains = dict(self.domains)
        for key, declared in domains.items():
            if not isinstance(declared, FeatureDomain):
                raise InputError(f"the domain of feature `{key}` must be a FeatureDomain")
        for split in splits:
            if split.feature in domains:
                domains[split.feature].check_split(split, tree=self.name)
        defaults = dict(self.defaults)
        for key, value in defaults.items():
            if key in numeric:
                _check_number(self.name, key, value, domains.get(key))
            elif key in categorical:
                _check_category(self.name, key, value)
        object.__setattr__(self, "defaults", MappingProxyType(defaults))
        object.__setattr__(self, "domains", MappingProxyType(domains))
        object.__setattr__(self, "numeric_features", numeric)
        object.__setattr__(self, "categorical_features", categorical)
        object.__setattr__(self, "_fn", _compile_node(self.root))
        checks: list[_Check] = []
        for name in sorted(numeric | categorical):
            domain = domains.get(name)  # never a category's: checked above
            lower, upper = (domain.lower, domain.upper) if domain else (-math.inf, math.inf)
            checks.append((name, name in numeric, defaults.get(name), domain, lower, upper))
        object.__setattr__(self, "_checks", tuple(checks))
        table = _region_table(self)
        object.__setattr__(self, "_table", table)
        plan: tuple[tuple[Any, ...], ...] = ()
        if table is not None:  # per feature: what the scalar batch path checks and looks up
            by_name = {c[0]: c for c in checks}
            plan = tuple(
                (name, by_name[name][2], by_name[name][3], by_name[name][4], by_name[name][5],
                 edges, stride)
                for name, edges, stride in zip(table.features, table.edge_values, table.strides,
                                               strict=True)
            )  # fmt: skip
        object.__setattr__(self, "_plan", plan)

    def __hash__(self) -> int:
        return hash(
            (
                self.name,
                self.root,
                tuple(sorted(self.defaults.items())),
                self.description,
                tuple(sorted(self.domains.items())),
            )
        )

    @property
    def features(self) -> frozenset[str]:
        """Every feature name the tree reads."""
        return self.numeric_features | self.categorical_features

    def with_domains(self, domains: Mapping[str, FeatureDomain]) -> DecisionTree:
        """This tree checking its features against ``domains`` (those it reads are kept)."""
        kept = {k: v for k, v in domains.items() if k in self.features}
        return replace(self, domains=kept)

    def splits(self) -> list[Split]:
        """Every split node, depth first in document order."""
        return _walk(self.root)

    def values(self, features: Mapping[str, object]) -> dict[str, FeatureValue]:
        """The validated values this tree reads from one feature record."""
        if not isinstance(features, Mapping):
            raise InputError(f"a feature record must be a mapping, got {type(features).__name__}")
        out: dict[str, FeatureValue] = {}
        tree = self.name
        for name, is_numeric, default, domain, lower, upper in self._checks:
            value = features.get(name)
            if value is None:
                if default is None:
                    raise _missing(name, tree, "the step record")
                value = default
            if is_numeric:
                if type(value) is float and lower <= value <= upper and math.isfinite(value):
                    out[name] = value
                else:
                    out[name] = _check_number(tree, name, value, domain)
            else:
                out[name] = _check_category(tree, name, value)
        return out

    def evaluate(self, features: Mapping[str, object]) -> tuple[float, float]:
        """``(f_friend, f_foe)`` for one feature record."""
        return self._fn(self.values(features))

    # -- vectorised -------------------------------------------------------------------------------
    def arrays(
        self,
        features: Mapping[str, object],
        n: int,
        *,
        agents: npt.NDArray[Any] | None = None,
        defaults: Mapping[str, npt.NDArray[Any]] | None = None,
    ) -> dict[str, npt.NDArray[Any]]:
        """Validated per-agent arrays (length ``n``) of the features this tree reads.

        The checks are those of :meth:`values`, agent by agent: a None (in an object array)
        takes the tree's default or is an error, a bool is a number only for a flag, every
        number must be finite and inside its domain. ``agents`` numbers the agents in error
        messages (a batch evaluating a subset of its agents passes their indices).

        Nothing is copied that needs no conversion: a float64 input array comes back as
        itself; a default comes from ``defaults`` (:meth:`default_arrays`, built once by a
        batch) or is built for this call.
        """
        out: dict[str, npt.NDArray[Any]] = {}
        for name, is_numeric, default, domain, _, _ in self._checks:
            raw = features.get(name)
            if raw is None:
                if default is None:
                    raise _missing(name, self.name, "the batch")
                known = None if defaults is None else defaults.get(name)
                out[name] = known if known is not None else _filled(default, n, is_numeric)
                continue
            arr = np.asarray(raw)
            if arr.ndim == 0:
                arr = np.full(n, arr.item(), dtype=arr.dtype)
            if arr.shape != (n,):
                raise InputError(f"feature `{name}` must have shape ({n},), got {arr.shape}")
            if is_numeric:
                out[name] = self._numbers(name, arr, default, domain, agents)
            else:
                out[name] = self._categories(name, arr, default, agents)
        return out

    def evaluate_columns(
        self, columns: Mapping[str, list[Any]], n: int
    ) -> list[tuple[float, float]] | None:
        """``(f_friend, f_foe)`` of ``n`` agents from one list of Python values per feature
        (a missing feature or a None takes the default), through the region table with a
        binary search per value; the checks of :meth:`values`, errors naming the agent. None
        when the tree has no region table."""
        table = self._table
        if table is None:
            return None
        index = [0] * n
        tree = self.name
        for name, default, domain, lower, upper, edges, stride in self._plan:
            values = columns.get(name)
            for i in range(n):
                x = None if values is None else values[i]
                if x is None:
                    if default is None:
                        raise _missing(name, tree, f"the batch for agent {i}")
                    x = float(default)
                if type(x) is not float or not lower <= x <= upper or not math.isfinite(x):
                    try:
                        x = _check_number(tree, name, x, domain)
                    except InputError as exc:
                        raise InputError(f"agent {i}: {exc}") from None
                index[i] += bisect.bisect_left(edges, x) * stride
        friend, foe = table.friend_list, table.foe_list
        return [(friend[k], foe[k]) for k in index]

    def default_arrays(self, n: int) -> dict[str, npt.NDArray[Any]]:
        """Each default as a read-only array for ``n`` agents (a batch builds them once)."""
        return {
            name: _filled(default, n, is_numeric)
            for name, is_numeric, default, _, _, _ in self._checks
            if default is not None
        }

    def _numbers(
        self,
        name: str,
        arr: npt.NDArray[Any],
        default: Any,
        domain: FeatureDomain | None,
        agents: npt.NDArray[Any] | None,
    ) -> FloatArray:
        tree = self.name
        kind = arr.dtype.kind
        if kind == "O":
            return np.array(
                _each_agent(
                    tree, name, arr, default, agents, lambda x: _check_number(tree, name, x, domain)
                ),
                dtype=np.float64,
            )
        if kind == "b":
            if domain is not None and not domain.flag:
                raise InputError(
                    f"feature `{name}` (tree `{tree}`) must be numbers, got booleans: " + _FLAG_ONLY
                )
            return arr.astype(np.float64)  # 0 or 1: finite, and inside a flag's [0, 1]
        if kind not in "iuf":
            raise InputError(f"feature `{name}` (tree `{tree}`) must be numbers")
        values = arr.astype(np.float64, copy=False)
        lower, upper = (domain.lower, domain.upper) if domain is not None else (-_FMAX, _FMAX)
        # two reductions refuse NaN (it fails both comparisons), infinities and the outside
        if not (max(lower, -_FMAX) <= values.min() and values.max() <= min(upper, _FMAX)):
            ok = (values >= max(lower, -_FMAX)) & (values <= min(upper, _FMAX))
            bad = ~np.isfinite(values)
            if bad.any():
                i = int(np.argmax(bad))
                raise InputError(
                    f"feature `{name}` of agent {_agent(agents, i)} is {values[i]}: features "
                    "must be finite"
                )
            if domain is not None:  # (without one, only a non-finite value fails the bounds)
                i = int(np.argmin(ok))
                where = _agent(agents, i)
                raise InputError(f"agent {where}: {_outside(tree, name, float(values[i]), domain)}")
        return values

    def _categories(
        self, name: str, arr: npt.NDArray[Any], default: Any, agents: npt.NDArray[Any] | None
    ) -> npt.NDArray[Any]:
        if arr.dtype.kind == "O":
            tree = self.name
            values = _each_agent(
                tree, name, arr, default, agents, lambda x: _check_category(tree, name, x)
            )
            out = np.empty(len(values), dtype=object)
            out[:] = values
            return out
        if arr.dtype.kind not in "biuUS":
            raise InputError(f"feature `{name}` (tree `{self.name}`) must be category names")
        return arr

    @functools.cached_property
    def _checked(self) -> _CheckedTable | None:
        return _checked_table(self)

    def batch_tables(self) -> tuple[FloatArray, FloatArray] | None:
        """``(f_friend, f_foe)`` per cell of :meth:`region_index` (NaN where a value is
        refused), or None when the tree has no such table (categories, too many cells)."""
        table = self._checked
        return None if table is None else (table.friend, table.foe)

    def region_index(self, features: Mapping[str, object], n: int) -> npt.NDArray[Any] | None:
        """Each agent's cell of :meth:`batch_tables` from float64 arrays (bools for flags),
        defaults for missing features; None for anything else (the caller then takes the
        checks of :meth:`arrays`). A refused value (NaN, infinite, outside its domain)
        lands in a NaN cell."""
        table = self._checked
        return None if table is None else table.index(features, n)

    def evaluate_batch(
        self,
        features: Mapping[str, object],
        n: int,
        *,
        agents: npt.NDArray[Any] | None = None,
        defaults: Mapping[str, npt.NDArray[Any]] | None = None,
    ) -> tuple[FloatArray, FloatArray]:
        """``(f_friend, f_foe)`` for ``n`` agents, as ``n`` calls of :meth:`evaluate` give."""
        arrays = self.arrays(features, n, agents=agents, defaults=defaults)
        if self._table is not None and n <= SEARCH_UP_TO:
            return self._table.evaluate(arrays)
        friend, foe = _evaluate_node(self.root, arrays, n)
        return friend, foe


def _filled(default: Any, n: int, is_numeric: bool) -> npt.NDArray[Any]:
    """``default`` for ``n`` agents, read-only (it was checked when the tree was built)."""
    arr = np.full(n, float(default) if is_numeric else default)
    arr.flags.writeable = False
    return arr


@dataclass(frozen=True)
class _RegionTable:
    """A numeric tree as a lookup table over the regions its band edges cut each feature into.

    Between (and on) consecutive edges every value takes the same branches, so one
    representative value per region, run through the tree, gives that region's leaf exactly.
    A value's region is the number of edges below it plus the number at or below it, one
    binary search among each edge and its float predecessor (``edges`` holds both).
    """

    features: tuple[str, ...]
    edge_values: tuple[tuple[float, ...], ...]
    strides: tuple[int, ...]
    friend_list: tuple[float, ...]
    foe_list: tuple[float, ...]

    # the arrays are built on first use: compiling a tree needs no numpy
    @functools.cached_property
    def edges(self) -> tuple[FloatArray, ...]:
        """Per feature, each edge and its float predecessor, sorted."""
        return tuple(np.array(e, dtype=np.float64) for e in self.edge_values)

    @functools.cached_property
    def friend(self) -> FloatArray:
        """f_friend per region (read-only)."""
        return _frozen(list(self.friend_list))

    @functools.cached_property
    def foe(self) -> FloatArray:
        """f_foe per region (read-only)."""
        return _frozen(list(self.foe_list))

    def evaluate(self, arrays: Mapping[str, npt.NDArray[Any]]) -> tuple[FloatArray, FloatArray]:
        """``(f_friend, f_foe)`` of every agent: a few binary searches and two lookups."""
        index: Any = None
        for name, edges, stride in zip(self.features, self.edges, self.strides, strict=True):
            region = edges.searchsorted(arrays[name], side="left")
            if stride != 1:
                region *= stride
            index = region if index is None else index + region
        return self.friend.take(index), self.foe.take(index)


def _representatives(edges: list[float]) -> list[float]:
    """One value per region: below the first edge, each edge, between edges, above the last."""
    values = [edges[0] - 1.0] if edges else [0.0]
    for i, edge in enumerate(edges):
        values.append(edge)
        values.append((edge + edges[i + 1]) / 2 if i + 1 < len(edges) else edge + 1.0)
    return values


def _region_table(tree: DecisionTree) -> _RegionTable | None:
    """The tree's region table, or None (a category split, or too many regions)."""
    splits = _walk(tree.root)
    if not splits or tree.categorical_features:
        return None
    cuts: dict[str, set[float]] = {}
    for split in splits:
        for branch in split.branches:
            band = branch.test
            assert isinstance(band, Band)
            cuts.setdefault(split.feature, set()).update(
                b for b in (band.lower, band.upper) if math.isfinite(b)
            )
    names = tuple(sorted(cuts))
    edges = [sorted(cuts[name]) for name in names]
    sizes = [2 * len(e) + 1 for e in edges]
    if math.prod(sizes) > _MAX_CELLS:
        return None
    strides = [math.prod(sizes[k + 1 :]) for k in range(len(sizes))]
    cells = itertools.product(*(_representatives(e) for e in edges))
    leaves = [tree._fn(dict(zip(names, cell, strict=True))) for cell in cells]
    doubled = tuple(
        tuple(sorted(float(v) for e in cut for v in (math.nextafter(e, -math.inf), e)))
        for cut in edges
    )
    friend = tuple(float(f) for f, _ in leaves)
    foe = tuple(float(f) for _, f in leaves)
    return _RegionTable(names, doubled, tuple(strides), friend, foe)


COUNT_FROM = 512
"""Batches from this size find regions by counting thresholds passed (one comparison per
threshold is cheaper there than a binary search per value); smaller ones search."""


@dataclass(frozen=True)
class _Feature:
    """How :class:`_CheckedTable` reads one feature: its thresholds (a region is how many
    lie below the value) and stride; a flag's region of false and the stride times the
    regions from false to true; a missing feature's default region."""

    name: str
    thresholds: FloatArray
    stride: int | None  # None for 1
    flag: tuple[int, Any] | None
    default: int | None
    search: Callable[[FloatArray], npt.NDArray[np.intp]] = field(repr=False)


@dataclass(frozen=True)
class _CheckedTable:
    """A numeric tree as a table over regions that also check the values.

    Per feature the thresholds are the tree's comparisons (``x > t``; ``x >= t`` is
    ``x > t⁻``) plus the domain's bounds (±the largest float without one), so every region
    is wholly inside or outside the domain; cells outside (and NaN, which no comparison
    passes and a binary search puts last) hold NaN.
    """

    features: tuple[_Feature, ...]
    friend: FloatArray
    foe: FloatArray

    def index(self, features: Mapping[str, object], n: int) -> npt.NDArray[Any] | None:
        if n < COUNT_FROM:
            return self._searched_index(features, n)
        index: Any = 0
        base = 0
        f64, boolean = _dtypes()
        for name, thresholds, stride, flag, default in self._plan:
            raw: Any = features.get(name)
            if raw is None:
                if default is None:
                    return None
                base += default
                continue
            if type(raw) is not np.ndarray or raw.shape != (n,):
                return None
            kind = raw.dtype
            if kind is f64:  # int16 counts: an int16 stride keeps them small
                region = _count_passed(raw, thresholds)
                index = index + (region if stride is None else region * np.int16(stride))
            elif kind is boolean and flag is not None:
                base += flag[0]
                region = raw.view(np.uint8)
                index = index + (region if flag[1] is None else region * flag[1])
            else:
                return None
        if type(index) is int:
            return np.full(n, index + base)
        if base:
            index += base
        found: npt.NDArray[Any] = index
        return found

    def _searched_index(self, features: Mapping[str, object], n: int) -> npt.NDArray[Any] | None:
        """:meth:`index` of a small batch: per number one binary search and one lookup of
        its region's offset (the stride times the region), per flag one lookup of its byte."""
        index: Any = None
        base = 0
        f64, boolean = _dtypes()
        for name, regions, flags, default, search in self._searched:
            raw: Any = features.get(name)
            if raw is None:
                if default is None:
                    return None
                base += default
                continue
            if type(raw) is not np.ndarray or raw.shape != (n,):
                return None
            kind = raw.dtype
            if kind is f64:
                region = regions(search(raw))
            elif kind is boolean and flags is not None:
                region = flags(raw.view(np.uint8))
            else:
                return None
            if index is None:
                index = region
            else:
                index += region  # a fresh array from the first lookup
        if index is None:
            return np.full(n, base)
        if base:
            index += base
        found: npt.NDArray[Any] = index
        return found

    @functools.cached_property
    def present(self) -> tuple[tuple[tuple[str, Any, Any], ...], tuple[str, ...], int] | None:
        """How a small batch reads a step where every feature is a plain array: per number
        its name, binary search and region offsets (``offsets[search(x)]``), then the flags
        (a bool adds 0 or 1), and ``shift``, the flags' regions of false, to be added to the
        sum (the caller's tables start there instead). None when a number comes after a
        flag or a flag's true lies more than one cell from its false."""
        numbers: list[tuple[str, Any, Any]] = []
        flags: list[str] = []
        shift = 0
        for f in self.features:
            if f.flag is None and not flags:
                offsets = np.arange(f.thresholds.size + 1, dtype=np.intp) * (f.stride or 1)
                numbers.append((f.name, f.search, offsets.__getitem__))
            elif f.flag is not None and f.flag[1] is None:
                flags.append(f.name)
                shift += f.flag[0]
            else:
                return None
        return (tuple(numbers), tuple(flags), shift) if numbers else None

    @functools.cached_property
    def _searched(self) -> tuple[tuple[Any, ...], ...]:
        plan = []
        for f in self.features:
            stride = f.stride or 1
            numbers = np.arange(f.thresholds.size + 1, dtype=np.intp) * stride
            flags = None
            if f.flag is not None:  # false, and true a stride's regions on
                flags = np.array([f.flag[0], f.flag[0] + (f.flag[1] or 1)], dtype=np.intp).take
            plan.append((f.name, numbers.take, flags, f.default, f.search))
        return tuple(plan)

    @functools.cached_property
    def _plan(self) -> tuple[tuple[Any, ...], ...]:
        return tuple((f.name, f.thresholds, f.stride, f.flag, f.default) for f in self.features)


@functools.cache
def _dtypes() -> tuple[Any, Any]:
    """numpy's float64 and bool dtypes (built on first use: numpy loads lazily here)."""
    return np.dtype(np.float64), np.dtype(np.bool_)


def _count_passed(x: FloatArray, thresholds: FloatArray) -> npt.NDArray[np.int16]:
    """How many thresholds lie below each value (NaN: none), as int16."""
    count = np.zeros(x.shape, dtype=np.int16)
    for t in thresholds.tolist():
        count += np.greater(x, t).view(np.int8)
    return count


def _checked_table(tree: DecisionTree) -> _CheckedTable | None:
    """The tree's checked region table (see :class:`_CheckedTable`), or None."""
    splits = _walk(tree.root)
    if not splits or tree.categorical_features:
        return None
    cuts: dict[str, set[float]] = {name: set() for name in tree.numeric_features}
    for split in splits:
        for branch in split.branches:
            band = branch.test
            assert isinstance(band, Band)
            found = cuts[split.feature]
            if math.isfinite(band.lower):  # x > lower, or x >= lower: x > lower⁻
                found.add(_below(band.lower) if band.lower_closed else band.lower)
            if math.isfinite(band.upper):  # x <= upper: not x > upper; x < upper likewise
                found.add(band.upper if band.upper_closed else _below(band.upper))
    # flags last: a bool's region then needs no multiplication (stride 1)
    is_flag = {n: (d := tree.domains.get(n)) is None or d.flag for n in cuts}
    names = tuple(sorted(cuts, key=lambda n: (is_flag[n], n)))
    bounds = []
    for name in names:
        domain = tree.domains.get(name)
        lower, upper = (domain.lower, domain.upper) if domain else (-math.inf, math.inf)
        lower, upper = max(lower, -_FMAX), min(upper, _FMAX)
        cuts[name].update((_below(lower), upper))
        bounds.append((lower, upper, domain))
    thresholds = [sorted(cuts[name]) for name in names]
    sizes = [len(t) + 1 for t in thresholds]
    if math.prod(sizes) > _MAX_CELLS:
        return None
    strides = [math.prod(sizes[k + 1 :]) for k in range(len(sizes))]
    reps = [[*t, math.inf] for t in thresholds]  # the highest value of each region
    friend, foe = [], []
    for cell in itertools.product(*reps):
        if all(lo <= x <= hi for x, (lo, hi, _) in zip(cell, bounds, strict=True)):
            leaf = tree._fn(dict(zip(names, cell, strict=True)))
        else:
            leaf = (math.nan, math.nan)
        friend.append(leaf[0])
        foe.append(leaf[1])
    features = []
    for name, t, stride, (_, _, domain) in zip(names, thresholds, strides, bounds, strict=True):
        arr = np.array(t, dtype=np.float64)
        flag = None
        if domain is None or domain.flag:  # a bool reads as 0 or 1
            false, true = int(arr.searchsorted(0.0)), int(arr.searchsorted(1.0))
            step = (true - false) * stride
            flag = (false * stride, None if step == 1 else np.int16(step))
        default = tree.defaults.get(name)
        at = None if default is None else int(arr.searchsorted(float(default))) * stride
        scale = None if stride == 1 else stride  # a searched region is intp
        features.append(_Feature(name, arr, scale, flag, at, arr.searchsorted))
    return _CheckedTable(tuple(features), _frozen(friend), _frozen(foe))


def _below(x: float) -> float:
    return math.nextafter(x, -math.inf)


def _frozen(values: list[float]) -> FloatArray:
    arr = np.array(values, dtype=np.float64)
    arr.flags.writeable = False
    return arr


def _evaluate_node(
    node: Node, arrays: Mapping[str, npt.NDArray[Any]], n: int
) -> tuple[FloatArray, FloatArray]:
    """Route every agent to its leaf with boolean masks, then add up the leaf values.

    Each agent reaches exactly one leaf, so ``sum(mask_leaf * value_leaf)`` is that leaf's
    value exactly; leaves sharing a value share one multiplication. Masked copies
    (``np.where``) are several times slower than this arithmetic on random masks.
    """
    leaves: list[tuple[BoolArray | None, float, float]] = []
    _route(node, arrays, None, leaves)
    return _sum(leaves, 1, n), _sum(leaves, 2, n)


def _route(
    node: Node,
    arrays: Mapping[str, npt.NDArray[Any]],
    active: BoolArray | None,
    leaves: list[tuple[BoolArray | None, float, float]],
) -> None:
    if isinstance(node, Leaf):
        leaves.append((active, float(node.friend), float(node.foe)))
        return
    x = arrays[node.feature]
    remaining = active
    for branch in node.branches:  # the first matching sibling wins
        test = branch.test
        hit = test.mask(x) if isinstance(test, Band) else np.isin(x, list(test.values))
        if remaining is not None:
            hit = hit & remaining
        if not hit.any():
            continue
        _route(branch.then, arrays, hit, leaves)
        remaining = ~hit if remaining is None else remaining & ~hit
        if not remaining.any():
            return
    _route(node.otherwise, arrays, remaining, leaves)


def _sum(leaves: list[tuple[BoolArray | None, float, float]], part: int, n: int) -> FloatArray:
    by_value: dict[float, BoolArray | None] = {}
    for mask, friend, foe in leaves:
        value = friend if part == 1 else foe
        if value == 0.0:
            continue
        if value in by_value:
            known = by_value[value]
            by_value[value] = None if known is None or mask is None else known | mask
        else:
            by_value[value] = mask
    out = np.zeros(n, dtype=np.float64)
    for value, where in by_value.items():
        if where is None:
            out += value
        else:
            out += np.multiply(where, value)
    return out
