"""Angry Birds levels: a Science-Birds-style XML format, a tolerant parser and validation.

The format follows the AIBIRDS level-generation platform (Science Birds)::

    <Level width="2">
      <Camera x="0" y="2" minWidth="20" maxWidth="30"/>
      <Birds> <Bird type="BirdRed"/> ... </Birds>
      <Slingshot x="-8" y="-2.5"/>
      <GameObjects>
        <Block type="RectMedium" material="wood" x="5.3" y="-3.28" rotation="90"/>
        <Pig type="BasicSmall" x="5.3" y="-2.5" rotation="0"/>
        <TNT x="4" y="-3.1" rotation="0"/>
        <Platform type="Platform" x="2" y="1" scaleX="3" scaleY="1"/>
      </GameObjects>
    </Level>

Science Birds files often leave ``<Camera ...>`` and ``<Slingshot ...>`` unclosed and declare
``utf-16`` while being UTF-8; the parser accepts both. Coordinates are world units with y up;
the ground is at ``GROUND_Y``. Every error names the file, the line and the element.
"""

from __future__ import annotations

import re
import xml.parsers.expat
from pathlib import Path

from coop_sa.errors import CoopSAError
from coop_sa.limits import MAX_LEVEL_BYTES, MAX_LEVEL_DEPTH, MAX_LEVEL_ELEMENTS, read_user_text
from games.angry_birds.physics import find_overlaps  # needs pymunk shapes
from games.angry_birds.pieces import (
    BIRD_TYPES,
    BLOCK_TYPE_NAMES,
    GROUND_Y,
    MATERIAL_NAMES,
    PIG_TYPE_NAMES,
    PIG_TYPES,
    PLATFORM_UNIT,
    X_MAX,
    X_MIN,
    Y_MAX,
    Block,
    Level,
    LevelError,
    Pig,
    Platform,
    Tnt,
)

# Science Birds leaves these open; close them so that expat accepts the file.
_UNCLOSED = re.compile(r"<(Camera|Slingshot)\b([^>]*?)(?<!/)>(?!\s*</\1>)", re.IGNORECASE)
_DECL = re.compile(r"^\s*<\?xml[^>]*\?>", re.IGNORECASE)


def _attr(attrs: dict[str, str], name: str, where: str, default: float | None = None) -> float:
    lower = {k.lower(): v for k, v in attrs.items()}
    if name.lower() not in lower:
        if default is None:
            raise LevelError(f"{where}: missing attribute {name!r}")
        return default
    text = lower[name.lower()]
    try:
        value = float(text)
    except ValueError:
        raise LevelError(f"{where}: attribute {name}={text!r} is not a number") from None
    if value != value or value in (float("inf"), float("-inf")):
        raise LevelError(f"{where}: attribute {name}={text!r} is not finite")
    return value


def _name(attrs: dict[str, str], name: str, default: str = "") -> str:
    lower = {k.lower(): v for k, v in attrs.items()}
    return lower.get(name.lower(), default).strip()


def _canon(value: str, known: tuple[str, ...]) -> str | None:
    """Case-insensitive match of ``value`` against ``known`` names."""
    for k in known:
        if k.lower() == value.lower():
            return k
    return None


def _xml_elements(text: str, source: str) -> list[tuple[str, dict[str, str], int]]:
    """Every element as (tag, attributes, line), in document order, within the nesting and
    element-count limits; Science Birds' unclosed tags and wrong declaration tolerated."""
    text = _DECL.sub("", text, count=1)
    text = _UNCLOSED.sub(lambda m: f"<{m.group(1)}{m.group(2)}/>", text)
    elements: list[tuple[str, dict[str, str], int]] = []
    depth = 0
    parser = xml.parsers.expat.ParserCreate()

    def start(tag: str, attrs: dict[str, str]) -> None:
        nonlocal depth
        line = parser.CurrentLineNumber
        if depth >= MAX_LEVEL_DEPTH:
            raise LevelError(f"{source}:{line}: <{tag}> is nested {depth + 1} deep; a "
                             f"level may nest at most {MAX_LEVEL_DEPTH}")
        if len(elements) >= MAX_LEVEL_ELEMENTS:
            raise LevelError(f"{source}:{line}: more than {MAX_LEVEL_ELEMENTS} elements; the "
                             "limit for a level")
        elements.append((tag, attrs, line))
        depth += 1

    def end(tag: str) -> None:
        nonlocal depth
        depth -= 1

    parser.StartElementHandler = start
    parser.EndElementHandler = end
    try:
        parser.Parse(text, True)
    except xml.parsers.expat.ExpatError as exc:
        raise LevelError(f"{source}:{exc.lineno}: malformed XML: "
                         f"{xml.parsers.expat.ErrorString(exc.code)}") from None
    return elements


def _bird(attrs: dict[str, str], where: str) -> str:
    """A ``<Bird>``'s type (default BirdRed)."""
    kind = _canon(_name(attrs, "type", "BirdRed"), BIRD_TYPES)
    if kind is None:
        raise LevelError(f"{where}: unknown bird type {_name(attrs, 'type')!r}; "
                         f"known: {', '.join(BIRD_TYPES)}")
    return kind


def _block(attrs: dict[str, str], where: str, line: int) -> Block:
    """A ``<Block>``: its type and material are required."""
    kind = _canon(_name(attrs, "type"), BLOCK_TYPE_NAMES)
    if kind is None:
        raise LevelError(f"{where}: unknown block type {_name(attrs, 'type')!r}; "
                         f"known: {', '.join(BLOCK_TYPE_NAMES)}")
    material = _canon(_name(attrs, "material"), MATERIAL_NAMES)
    if material is None:
        raise LevelError(f"{where}: unknown material {_name(attrs, 'material')!r}; "
                         f"known: {', '.join(MATERIAL_NAMES)}")
    return Block(kind, material, _attr(attrs, "x", where), _attr(attrs, "y", where),
                 _attr(attrs, "rotation", where, 0.0), line)


def _pig(attrs: dict[str, str], where: str, line: int) -> Pig:
    """A ``<Pig>`` (default type BasicSmall)."""
    kind = _canon(_name(attrs, "type", "BasicSmall"), PIG_TYPE_NAMES)
    if kind is None:
        raise LevelError(f"{where}: unknown pig type {_name(attrs, 'type')!r}; "
                         f"known: {', '.join(PIG_TYPE_NAMES)}")
    return Pig(kind, _attr(attrs, "x", where), _attr(attrs, "y", where),
               _attr(attrs, "rotation", where, 0.0), line)


def _platform(attrs: dict[str, str], where: str, line: int) -> Platform:
    """A ``<Platform>``: its scale is in platform units and must be positive."""
    sx = _attr(attrs, "scaleX", where, 1.0)
    sy = _attr(attrs, "scaleY", where, 1.0)
    if sx <= 0 or sy <= 0:
        raise LevelError(f"{where}: scaleX and scaleY must be > 0")
    return Platform(_attr(attrs, "x", where), _attr(attrs, "y", where),
                    sx * PLATFORM_UNIT, sy * PLATFORM_UNIT,
                    _attr(attrs, "rotation", where, 0.0), line)


def parse_level(text: str, source: str = "<string>", name: str | None = None) -> Level:
    """Parse and validate a level; a LevelError names the file, line and element."""
    elements = _xml_elements(text, source)
    if not elements or elements[0][0].lower() != "level":
        raise LevelError(f"{source}:1: the root element must be <Level>")
    level = Level(name=name or Path(source).stem, birds=[], source=source)
    seen_birds = seen_sling = False
    for tag, attrs, line in elements[1:]:
        where = f"{source}:{line}: <{tag}>"
        low = tag.lower()
        if low == "birds":
            seen_birds = True
        elif low == "bird":
            level.birds.append(_bird(attrs, where))
        elif low == "slingshot":
            seen_sling = True
            level.slingshot = (_attr(attrs, "x", where), _attr(attrs, "y", where))
        elif low == "block":
            level.blocks.append(_block(attrs, where, line))
        elif low == "pig":
            level.pigs.append(_pig(attrs, where, line))
        elif low == "tnt":
            level.tnt.append(Tnt(_attr(attrs, "x", where), _attr(attrs, "y", where),
                                 _attr(attrs, "rotation", where, 0.0), line))
        elif low == "platform":
            level.platforms.append(_platform(attrs, where, line))
        # Camera, GameObjects, Score and unknown decorations are accepted and ignored.
    if not seen_birds or not level.birds:
        raise LevelError(f"{source}: the level has no birds (add <Birds><Bird type=\"BirdRed\"/>"
                         f"</Birds>)")
    if not seen_sling:
        level.slingshot = (-8.0, -2.5)
    validate(level)
    return level


def validate(level: Level) -> None:
    """Check what the physics needs: pigs inside the world and no overlap at rest."""
    src = level.source
    if not level.pigs:
        raise LevelError(f"{src}: the level has no pigs")
    sx, sy = level.slingshot
    if not (X_MIN <= sx <= X_MAX and GROUND_Y <= sy <= Y_MAX):
        raise LevelError(f"{src}: <Slingshot> at ({sx}, {sy}) is outside the world "
                         f"x in [{X_MIN}, {X_MAX}], y in [{GROUND_Y}, {Y_MAX}]")
    for pig in level.pigs:
        r = PIG_TYPES[pig.type]
        if not (X_MIN + r <= pig.x <= X_MAX - r and GROUND_Y + r - 0.02 <= pig.y <= Y_MAX):
            raise LevelError(f"{src}:{pig.line}: <Pig> at ({pig.x}, {pig.y}) is outside the "
                             f"world x in [{X_MIN}, {X_MAX}], y in [{GROUND_Y}, {Y_MAX}]")
    for block in level.blocks:
        if not (X_MIN <= block.x <= X_MAX and GROUND_Y <= block.y <= Y_MAX):
            raise LevelError(f"{src}:{block.line}: <Block> at ({block.x}, {block.y}) is "
                             f"outside the world")
    overlap = find_overlaps(level)
    if overlap is not None:
        (tag_a, line_a), (tag_b, line_b), depth = overlap
        raise LevelError(f"{src}:{line_a}: <{tag_a}> overlaps <{tag_b}> of line {line_b} "
                         f"by {depth:.3f} at rest")


def _encoding(path: Path) -> str:
    """UTF-16 for a file that starts with its byte-order mark (Science Birds writes some
    levels so), else UTF-8 (with or without a BOM)."""
    try:
        with path.open("rb") as f:
            head = f.read(2)
    except OSError:
        return "utf-8-sig"     # read_user_text says what is wrong
    return "utf-16" if head in (b"\xff\xfe", b"\xfe\xff") else "utf-8-sig"


def load_level(path: str | Path) -> Level:
    path = Path(path)
    text = read_user_text(path, "level", MAX_LEVEL_BYTES, LevelError, _encoding(path))
    return parse_level(text, source=str(path), name=path.stem)


def dumps_level(level: Level) -> str:
    """The level as Science-Birds-style XML (parse_level reads it back)."""
    out = ['<?xml version="1.0" encoding="utf-8"?>', '<Level width="2">',
           '  <Camera x="0" y="2" minWidth="20" maxWidth="30"/>', "  <Birds>"]
    out += [f'    <Bird type="{b}"/>' for b in level.birds]
    out += ["  </Birds>", f'  <Slingshot x="{level.slingshot[0]:g}" y="{level.slingshot[1]:g}"/>',
            "  <GameObjects>"]
    for b in level.blocks:
        out.append(f'    <Block type="{b.type}" material="{b.material}" x="{b.x:.4f}" '
                   f'y="{b.y:.4f}" rotation="{b.rotation:g}"/>')
    for p in level.pigs:
        out.append(f'    <Pig type="{p.type}" material="" x="{p.x:.4f}" y="{p.y:.4f}" '
                   f'rotation="{p.rotation:g}"/>')
    for t in level.tnt:
        out.append(f'    <TNT type="" x="{t.x:.4f}" y="{t.y:.4f}" rotation="{t.rotation:g}"/>')
    for p in level.platforms:
        out.append(f'    <Platform type="Platform" x="{p.x:.4f}" y="{p.y:.4f}" '
                   f'scaleX="{p.width / PLATFORM_UNIT:.4f}" scaleY="{p.height / PLATFORM_UNIT:.4f}"'
                   f' rotation="{p.rotation:g}"/>')
    out += ["  </GameObjects>", "</Level>", ""]
    return "\n".join(out)


LEVEL_DIR = Path(__file__).parent / "levels"
# The shipped level sets, one folder each under LEVEL_DIR: "easy" (12 small levels) and
# "competition" (Science-Birds-style buildings). The game (env(), `coop-sa play`) plays the
# easy set unless told otherwise (quick games); the paper's experiment (`coop-sa reproduce
# angry-birds`), the learned player's training (`coop-sa train angry-birds`) and the speed
# benchmark default to the competition set. Every command chooses with `--level-set` (or
# the game argument level_set); these two names are the only place the defaults are set.
LEVEL_SETS = ("easy", "competition")
DEFAULT_LEVEL_SET = "easy"
EXPERIMENT_LEVEL_SET = "competition"


def check_level_set(name: str, error: type[CoopSAError] = LevelError,
                    what: str = "level set") -> str:
    """``name`` if it is one of ``LEVEL_SETS``, else ``error`` saying which are known."""
    if name not in LEVEL_SETS:
        raise error(f"unknown {what} {name!r}; known: {', '.join(LEVEL_SETS)}")
    return name


def shipped_level_paths(level_set: str = DEFAULT_LEVEL_SET) -> list[Path]:
    check_level_set(level_set)
    return sorted((LEVEL_DIR / level_set).glob("*.xml"))


def shipped_levels(level_set: str = DEFAULT_LEVEL_SET) -> list[Level]:
    return [load_level(p) for p in shipped_level_paths(level_set)]
