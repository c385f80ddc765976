"""Reading a spec's text into a validated :class:`~symdyn.robot.spec.RobotSpec`."""

from __future__ import annotations

import warnings
from typing import Any

from symdyn.errors import SpecError, SpecWarning
from symdyn.robot.expressions import RESERVED_NAMES
from symdyn.robot.fields import (
    CONVENTIONS,
    DEFAULT_GRAVITY,
    INERTIA_NAMES,
    INERTIAL_FIELDS,
    MAX_LINKS,
    MAX_SPEC_CHARS,
    PAYLOAD_FIELDS,
    PHYSICAL_MODES,
    ROBOT_NAME,
    ROBOT_NAME_LENGTH,
    TOP_FIELDS,
    XYZ,
)
from symdyn.robot.link_reader import parse_link, placement_sequence
from symdyn.robot.parameters import parse_parameters
from symdyn.robot.spec import PayloadSpec, RobotSpec
from symdyn.robot.validation import (
    SpecContext,
    check_link,
    check_payload,
    resolve_inertia,
)
from symdyn.robot.values import describe
from symdyn.robot.yaml_reader import read_yaml


def _parse_name(ctx: SpecContext, name: Any) -> str:
    rule = ("a robot name is lower-case letters, digits and underscores, starting with a "
            f"letter ([a-z][a-z0-9_]*, at most {ROBOT_NAME_LENGTH} characters), because it "
            "is used in file and C symbol names")
    if not isinstance(name, str):
        raise ctx.error(f"got {describe(name)}; {rule}", None, "name")
    if not ROBOT_NAME.match(name) or len(name) > ROBOT_NAME_LENGTH:
        raise ctx.error(f"robot name {describe(name)} is not allowed; {rule}", None, "name")
    if name in RESERVED_NAMES:
        raise ctx.error(f"robot name {name!r} is a reserved word (a C or Python keyword, or a "
                        "name the generated code uses); choose another", None, "name")
    return name


def _choice(ctx: SpecContext, raw: Any, allowed: tuple[str, ...], field: str) -> str:
    if not isinstance(raw, str) or raw not in allowed:
        raise ctx.error(f"must be one of {', '.join(allowed)}, got {describe(raw)}",
                        None, field)
    return raw


def parse_tool(ctx: SpecContext, raw: Any, strict: bool) -> tuple:
    """The ``tool`` field: one ``{xyz, rpy}`` mapping or a non-empty list of them.

    Returns the placements ``((xyz, rpy), ...)``, exact, applied left to right.

    Examples
    --------
    >>> ctx = SpecContext("arm.yaml")
    >>> parse_tool(ctx, {"xyz": [0, 0, "0.1"]}, False)
    (((0, 0, 1/10), (0, 0, 0)),)
    >>> parse_tool(ctx, {"xyz": [0, 0]}, False)
    Traceback (most recent call last):
    ...
    symdyn.errors.SpecError: arm.yaml: field tool.xyz: expected a list of 3 values [x, y, z], got 2 values
    """
    return placement_sequence(ctx, raw, None, "tool", strict)


def parse_payload(ctx: SpecContext, raw: Any, strict: bool) -> PayloadSpec:
    """The ``payload`` field: ``{mass, com, inertia}`` of a body fixed to the tool frame.

    Examples
    --------
    >>> ctx = SpecContext("arm.yaml")
    >>> parse_payload(ctx, {"mass": "0.5", "com": [0, 0, "0.05"],
    ...                     "inertia": ["1e-3", "1e-3", "1e-3", 0, 0, 0]}, False).mass
    1/2
    >>> parse_payload(ctx, {"mass": -1, "com": [0, 0, 0], "inertia": [0, 0, 0, 0, 0, 0]}, False)
    Traceback (most recent call last):
    ...
    symdyn.errors.SpecError: arm.yaml: field payload.mass: the payload mass (kg) must be >= 0, got -1
    """
    block = ctx.mapping(raw, PAYLOAD_FIELDS, PAYLOAD_FIELDS, None, "payload")
    payload = PayloadSpec(ctx.value(block["mass"], None, "payload.mass"),
                          ctx.vector(block["com"], XYZ, None, "payload.com"),
                          ctx.vector(block["inertia"], INERTIA_NAMES, None, "payload.inertia"))
    check_payload(ctx, payload, strict)
    return payload


def _parse_spec(data: Any, source: str, strict: bool) -> RobotSpec:
    ctx = SpecContext(source)
    data = ctx.mapping(data, TOP_FIELDS, ("name", "convention", "links"), None, None,
                       what="the top level of a spec to be a mapping of fields")
    name = _parse_name(ctx, data["name"])
    description = data.get("description", "")
    if not isinstance(description, str):
        raise ctx.error(f"expected text, got {describe(description)}", None, "description")
    convention = _choice(ctx, data["convention"], CONVENTIONS, "convention")
    spec_strict = data.get("strict", False)
    if not isinstance(spec_strict, bool):
        raise ctx.error(f"expected true or false, got {describe(spec_strict)}", None, "strict")
    strict = bool(strict) or spec_strict
    physical = _choice(ctx, data.get("physical", "check"), PHYSICAL_MODES, "physical")
    symbolic, ctx.declared = parse_parameters(ctx, data.get("parameters", "numeric"))
    ctx.note = data.get("warning_note", "")
    if not isinstance(ctx.note, str):
        raise ctx.error(f"expected text, got {describe(ctx.note)}", None, "warning_note")
    ctx.note = " ".join(ctx.note.split())
    links_raw = data["links"]
    if not isinstance(links_raw, list):
        raise ctx.error(f"expected a list of links, got {describe(links_raw)}", None, "links")
    if not links_raw:
        raise ctx.error("a robot needs at least one link", None, "links")
    if len(links_raw) > MAX_LINKS:
        raise ctx.error(f"a robot may have at most {MAX_LINKS} links, got {len(links_raw)}",
                        None, "links")
    if symbolic:
        meanings = ("the mass", "com x", "com y", "com z") + INERTIA_NAMES
        ctx.generated = {f"{base}{k}": (k, meaning)
                         for k in range(1, len(links_raw) + 1)
                         for base, meaning in zip(INERTIAL_FIELDS, meanings)}
    gravity = (ctx.vector(data["gravity"], XYZ, None, "gravity") if "gravity" in data
               else DEFAULT_GRAVITY)
    links = []
    for k, raw in enumerate(links_raw, start=1):
        link = parse_link(ctx, raw, k, symbolic, convention, strict)
        check_link(ctx, link, k, strict)
        links.append(link)
    tool = parse_tool(ctx, data["tool"], strict) if "tool" in data else ()
    payload = parse_payload(ctx, data["payload"], strict) if "payload" in data else None
    nonphysical = resolve_inertia(ctx, physical, strict)
    unused = [name for name in ctx.declared if name not in ctx.symbols]
    if unused:
        message = (f"declares {', '.join(repr(u) for u in unused)}, which no value uses, so "
                   "it is no parameter of the model")
        if strict:
            raise ctx.error(message + "; strict mode turns this warning into an error",
                            None, "parameters")
        ctx.warn(message, None, "parameters")
    return RobotSpec(name=name, description=description.strip(), convention=convention,
                     gravity=tuple(gravity), links=tuple(links),
                     params=tuple(ctx.symbols.values()), source=source, strict=strict,
                     warnings=tuple(ctx.warnings), physical=physical,
                     nonphysical=nonphysical, tool=tool, payload=payload)


def load_spec_text(text: str, source: str = "<string>", strict: bool = False) -> RobotSpec:
    """Parse and validate spec text.

    Parameters
    ----------
    text : str
        YAML text of the spec (bytes are accepted if they are UTF-8).
    source : str
        Name used in error messages and generated-file stamps.
    strict : bool
        Turn warnings (e.g. an inertia breaking the triangle inequality) into errors.

    Returns
    -------
    RobotSpec

    Raises
    ------
    SpecError
        For every malformed or impossible spec, naming the source, the link
        and the field and saying what is allowed. No other exception comes
        out for any text.

    Warns
    -----
    SpecWarning
        For physically doubtful but usable data, when not strict.

    Examples
    --------
    >>> load_spec_text("name: arm\\nconvention: standard\\nlinks: []\\n", "arm.yaml")
    Traceback (most recent call last):
    ...
    symdyn.errors.SpecError: arm.yaml: field links: a robot needs at least one link
    """
    return read_spec(text, source, strict, stacklevel=3)


def read_spec(text: Any, source: str, strict: bool, stacklevel: int) -> RobotSpec:
    if isinstance(text, (bytes, bytearray)):
        try:
            text = bytes(text).decode("utf-8")
        except UnicodeDecodeError as exc:
            raise SpecError(f"the spec is not UTF-8 text (byte 0x{exc.object[exc.start]:02x} "
                            f"at position {exc.start})", source=source) from None
    if not isinstance(text, str):
        raise TypeError(f"load_spec_text expects the text of a spec, got {type(text).__name__}")
    if len(text) > MAX_SPEC_CHARS:
        raise SpecError(f"the spec is longer than {MAX_SPEC_CHARS:,} characters",
                        source=source)
    data = read_yaml(text, source)
    if data is None:
        raise SpecError("the spec is empty (expected a mapping with name, convention and "
                        "links)", source=source)
    try:
        spec = _parse_spec(data, source, strict)
    except RecursionError:
        raise SpecError("the spec is nested too deeply", source=source) from None
    for message in spec.warnings:
        warnings.warn(message, SpecWarning, stacklevel=stacklevel)
    return spec
