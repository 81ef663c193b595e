"""Modelica unit strings: their SI base-unit exponents (FMI 2.0 ``<BaseUnit>``) and the units of
derivatives written the way the Modelica specification writes units (``m/s2``, not ``(m/s)/s``).

The grammar is the one of the Modelica specification (section 19.1, "unit expressions"):
factors joined by ``.``, each an SI symbol with an optional prefix and an optional signed
integer exponent (``kg.m2``, ``m.s-2``), a ``/`` with one factor or a parenthesised expression
after it (``N.m/(rad.s)``), ``1`` for no unit. Chained divisions ``(m/s)/s`` are read too.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field

# The FMI 2.0 BaseUnit attributes, in the order of the schema.
BASE = ("kg", "m", "s", "A", "K", "mol", "cd", "rad")

# symbol -> (factor, {base: exponent}, offset); value in SI = factor * value + offset
_SYMBOLS: dict[str, tuple[float, dict[str, int], float]] = {
    "kg": (1.0, {"kg": 1}, 0.0), "m": (1.0, {"m": 1}, 0.0), "s": (1.0, {"s": 1}, 0.0),
    "A": (1.0, {"A": 1}, 0.0), "K": (1.0, {"K": 1}, 0.0), "mol": (1.0, {"mol": 1}, 0.0),
    "cd": (1.0, {"cd": 1}, 0.0), "rad": (1.0, {"rad": 1}, 0.0),
    "g": (1e-3, {"kg": 1}, 0.0),
    "sr": (1.0, {"rad": 2}, 0.0),
    "Hz": (1.0, {"s": -1}, 0.0),
    "N": (1.0, {"kg": 1, "m": 1, "s": -2}, 0.0),
    "Pa": (1.0, {"kg": 1, "m": -1, "s": -2}, 0.0),
    "J": (1.0, {"kg": 1, "m": 2, "s": -2}, 0.0),
    "W": (1.0, {"kg": 1, "m": 2, "s": -3}, 0.0),
    "C": (1.0, {"A": 1, "s": 1}, 0.0),
    "V": (1.0, {"kg": 1, "m": 2, "s": -3, "A": -1}, 0.0),
    "F": (1.0, {"kg": -1, "m": -2, "s": 4, "A": 2}, 0.0),
    "Ohm": (1.0, {"kg": 1, "m": 2, "s": -3, "A": -2}, 0.0),
    "S": (1.0, {"kg": -1, "m": -2, "s": 3, "A": 2}, 0.0),
    "Wb": (1.0, {"kg": 1, "m": 2, "s": -2, "A": -1}, 0.0),
    "T": (1.0, {"kg": 1, "s": -2, "A": -1}, 0.0),
    "H": (1.0, {"kg": 1, "m": 2, "s": -2, "A": -2}, 0.0),
    "lm": (1.0, {"cd": 1, "rad": 2}, 0.0),
    "lx": (1.0, {"cd": 1, "rad": 2, "m": -2}, 0.0),
    "Bq": (1.0, {"s": -1}, 0.0),
    "Gy": (1.0, {"m": 2, "s": -2}, 0.0),
    "Sv": (1.0, {"m": 2, "s": -2}, 0.0),
    "kat": (1.0, {"mol": 1, "s": -1}, 0.0),
    "degC": (1.0, {"K": 1}, 273.15),
    "degF": (5.0 / 9.0, {"K": 1}, 273.15 - 32.0 * 5.0 / 9.0),
    "deg": (math.pi / 180.0, {"rad": 1}, 0.0),
    "rev": (2.0 * math.pi, {"rad": 1}, 0.0),
    "rpm": (2.0 * math.pi / 60.0, {"rad": 1, "s": -1}, 0.0),
    "min": (60.0, {"s": 1}, 0.0), "h": (3600.0, {"s": 1}, 0.0), "d": (86400.0, {"s": 1}, 0.0),
    "l": (1e-3, {"m": 3}, 0.0), "L": (1e-3, {"m": 3}, 0.0),
    "bar": (1e5, {"kg": 1, "m": -1, "s": -2}, 0.0),
}
_PREFIXES = {"Y": 1e24, "Z": 1e21, "E": 1e18, "P": 1e15, "T": 1e12, "G": 1e9, "M": 1e6, "k": 1e3,
             "h": 1e2, "da": 1e1, "d": 1e-1, "c": 1e-2, "m": 1e-3, "u": 1e-6, "\u00b5": 1e-6,
             "n": 1e-9, "p": 1e-12, "f": 1e-15, "a": 1e-18, "z": 1e-21, "y": 1e-24}
_TOKEN = re.compile(r"\s*(?:(?P<operand>[A-Za-z\u00b5]+)(?P<exp>[+-]?\d+)?|(?P<one>1)|(?P<op>[./()]))")


class UnitError(ValueError):
    """A unit string the grammar or the symbol table does not know."""


@dataclass
class Unit:
    """A unit as a product of symbols with exponents, in the order they were written."""

    factors: dict[str, int] = field(default_factory=dict)

    def times(self, other: Unit, sign: int = 1) -> Unit:
        factors = dict(self.factors)
        for symbol, exponent in other.factors.items():
            factors[symbol] = factors.get(symbol, 0) + sign * exponent
        return Unit({s: e for s, e in factors.items() if e != 0})

    def text(self) -> str:
        """The unit in the specification's form: ``kg.m2``, ``m/s2``, ``N.m/(rad.s)``, ``1/s``."""
        def join(items: list[tuple[str, int]]) -> str:
            return ".".join(s if e == 1 else f"{s}{e}" for s, e in items)

        numerator = [(s, e) for s, e in self.factors.items() if e > 0]
        denominator = [(s, -e) for s, e in self.factors.items() if e < 0]
        top = join(numerator) or "1"
        if not denominator:
            return top
        bottom = join(denominator)
        return f"{top}/{bottom}" if len(denominator) == 1 else f"{top}/({bottom})"


@dataclass(frozen=True)
class BaseUnit:
    """SI value = factor * value + offset, in kg^kg m^m s^s A^A K^K mol^mol cd^cd rad^rad."""

    exponents: tuple[int, ...]
    factor: float = 1.0
    offset: float = 0.0

    def as_dict(self) -> dict[str, int]:
        return {b: e for b, e in zip(BASE, self.exponents, strict=True) if e}


def parse(text: str) -> Unit:
    """A unit string as its factors; :class:`UnitError` when it does not follow the grammar."""
    tokens = []
    position = 0
    text = text.strip()
    while position < len(text):
        match = _TOKEN.match(text, position)
        if not match or match.end() == position:
            raise UnitError(f"unit {text!r}: cannot read {text[position:]!r}")
        tokens.append(match)
        position = match.end()
    stream = iter(tokens + [None])
    current = [next(stream)]

    def advance():
        current[0] = next(stream)

    def peek(op: str) -> bool:
        return current[0] is not None and current[0].group("op") == op

    def factor() -> Unit:
        token = current[0]
        if token is None:
            raise UnitError(f"unit {text!r} ends too early")
        if token.group("one"):
            advance()
            return Unit()
        if token.group("operand"):
            advance()
            symbol, exponent = token.group("operand"), int(token.group("exp") or 1)
            _symbol(symbol, text)
            return Unit({symbol: exponent})
        if peek("("):
            advance()
            inner = expression()
            if not peek(")"):
                raise UnitError(f"unit {text!r}: missing ')'")
            advance()
            return inner
        raise UnitError(f"unit {text!r}: unexpected {token.group(0).strip()!r}")

    def product() -> Unit:
        result = factor()
        while peek("."):
            advance()
            result = result.times(factor())
        return result

    def expression() -> Unit:
        result = product()
        while peek("/"):
            advance()
            result = result.times(factor(), -1)
        return result

    unit = expression()
    if current[0] is not None:
        raise UnitError(f"unit {text!r}: unexpected {current[0].group(0).strip()!r}")
    return unit


def _symbol(symbol: str, text: str) -> tuple[float, dict[str, int], float]:
    """(factor, base exponents, offset) of one symbol, a prefix allowed before it."""
    if symbol in _SYMBOLS:
        return _SYMBOLS[symbol]
    for prefix in sorted(_PREFIXES, key=len, reverse=True):
        rest = symbol[len(prefix):]
        if symbol.startswith(prefix) and rest in _SYMBOLS and rest != "kg":
            factor, exponents, offset = _SYMBOLS[rest]
            if offset:
                break
            return _PREFIXES[prefix] * factor, exponents, 0.0
    raise UnitError(f"unit {text!r}: unknown symbol {symbol!r}")


def base_unit(text: str) -> BaseUnit:
    """The ``<BaseUnit>`` of a unit string (:class:`UnitError` when it is not a known unit)."""
    unit = parse(text)
    exponents = dict.fromkeys(BASE, 0)
    factor, offset = 1.0, 0.0
    for symbol, power in unit.factors.items():
        f, base, off = _symbol(symbol, text)
        if off and (power != 1 or len(unit.factors) > 1):
            off = 0.0  # an offset unit inside a product is a difference (K per degC)
        factor *= f ** power
        offset += off
        for b, e in base.items():
            exponents[b] += e * power
    return BaseUnit(tuple(exponents[b] for b in BASE), factor, offset)


def derivative_unit(unit: str | None) -> str | None:
    """The unit of the time derivative of a quantity in ``unit`` (``m/s`` -> ``m/s2``); a unit
    that does not parse gets ``/s`` appended as it is (``(x)/s``)."""
    if not unit:
        return None
    try:
        return parse(unit).times(Unit({"s": 1}), -1).text()
    except UnitError:
        return f"{unit}/s" if "/" not in unit else f"({unit})/s"
