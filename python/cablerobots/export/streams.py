"""``actualStream`` of stream connectors (Modelica 3.6, section 15.3), on rumoca's flat model.

rumoca 0.9.13 resolves ``inStream`` where two connectors are connected (and leaves it a
call elsewhere), but leaves ``actualStream(c.h)`` as a call of an unknown function. It is

    actualStream(c.h) = if c.m_flow > 0 then inStream(c.h) else c.h

with ``c.m_flow`` the flow variable of the connector and ``inStream(c.h)`` the stream
variable of the other connector of its connection set (of two; the set is read from
rumoca's flow-sum equation). Connection sets of more connectors (mixing) are refused.
"""

from __future__ import annotations

from typing import Any

from ..errors import UnsupportedConstructError
from .inner_outer import split_name
from .source_map import SourceMap

FLOW_SUM = "flow sum equation"


def resolve_actual_stream(dae: dict, flat: dict, sources: SourceMap) -> None:
    """Replace every ``actualStream(c.h)`` of ``dae`` by its if-expression, and every
    ``inStream(c.h)`` rumoca left, by the stream variable it stands for (see above)."""
    calls = [(node, operator) for node in _nodes(dae)
             if (operator := _call_name(node)) in ("actualStream", "inStream")]
    if not calls:
        return
    variables = flat.get("variables") or {}
    sets = _flow_sets(dae)
    for node, operator in calls:
        call = node["FunctionCall"]
        span = call.get("span") or _span(node)
        name, flow, inside = _stream_of(call, operator, variables, sets, sources.locate(span))
        node.clear()
        if operator == "inStream":
            node.update(_var(inside, span))
            continue
        node["If"] = {
            "branches": [[{"Binary": {"op": "Gt", "lhs": _var(flow, span), "rhs": _zero(span), "span": span}},
                          _var(inside, span)]],
            "else_branch": _var(name, span),
            "span": span,
        }


def _stream_of(call: dict, operator: str, variables: dict, sets: dict[str, list[str]],
               where: str) -> tuple[str, str, str]:
    """(the stream variable, the flow variable of its connector, the variable inStream of it
    stands for) of an inStream/actualStream call."""
    args = call.get("args") or []
    ref = args[0].get("VarRef") if len(args) == 1 and isinstance(args[0], dict) else None
    name = _ref_name(ref) if ref else None
    if ref is None or name is None or ref.get("subscripts") or not (variables.get(name) or {}).get("stream"):
        raise UnsupportedConstructError(
            f"unsupported Modelica construct: {operator}() of an expression that is not a stream variable ({where})")
    parts = split_name(name)
    connector, field = ".".join(parts[:-1]), parts[-1]
    flows = [v for v, e in variables.items() if e.get("flow") and v.startswith(connector + ".")
             and "." not in v[len(connector) + 1:]]
    if len(flows) != 1:
        raise UnsupportedConstructError(
            f"unsupported Modelica construct: {operator}() of {name}, whose connector has {len(flows)} flow "
            f"variables ({where})")
    flow = flows[0]
    members = sets.get(flow, [flow])
    others = [m for m in members if m != flow]
    if len(others) > 1:
        raise UnsupportedConstructError(
            f"unsupported Modelica construct: {operator}() of {name} in a connection of {len(members)} stream "
            f"connectors (mixing) ({where}); the builtin backend supports connections of two")
    # an unconnected connector: inStream(c.h) is c.h (section 15.2)
    inside = ".".join(split_name(others[0])[:-1]) + "." + field if others else name
    return name, flow, inside


def _flow_sets(dae: dict) -> dict[str, list[str]]:
    """flow variable -> the flow variables of its connection set, from rumoca's flow-sum
    equations (``a.f + b.f = 0``)."""
    out: dict[str, list[str]] = {}
    for eq in dae.get("f_x") or []:
        if not str(eq.get("origin") or "").startswith(FLOW_SUM):
            continue
        members = [name for n in _nodes(eq.get("rhs"))
                   if "VarRef" in n and (name := _ref_name(n["VarRef"])) is not None]
        for member in members:
            out[member] = members
    return out


def _nodes(root: Any):
    stack = [root]
    while stack:
        item = stack.pop()
        if isinstance(item, dict):
            yield item
            stack.extend(v for v in item.values() if isinstance(v, (dict, list)))
        elif isinstance(item, list):
            stack.extend(item)


def _call_name(node: dict) -> str | None:
    call = node.get("FunctionCall")
    if not isinstance(call, dict):
        return None
    name = call.get("name")
    return name.get("name") if isinstance(name, dict) else name


def _ref_name(ref: dict) -> str | None:
    name = ref.get("name")
    return name.get("name") if isinstance(name, dict) else name


def _span(node: dict) -> dict | None:
    for value in node.values():
        if isinstance(value, dict) and isinstance(value.get("span"), dict):
            return value["span"]
    return None


def _var(name: str, span: dict | None) -> dict:
    return {"VarRef": {"name": {"name": name}, "subscripts": [], "span": span}}


def _zero(span: dict | None) -> dict:
    return {"Literal": {"value": {"Real": 0.0}, "span": span}}
