"""Reading untrusted input: the one place files, YAML and JSON enter the library.

Everything here runs before a document is built, with the limits of `factory_planning.limits`:
files are read up to a size limit, bytes must be UTF-8 (the refusal names the line), YAML is
scanned event by event (nesting depth, node count, duplicate keys, aliases, integer literals)
before any object is constructed, and JSON is checked for nesting depth, duplicate keys,
non-finite numbers and huge integer literals. Every refusal is an :class:`InputError` whose
message is one line: `<source>: <where>: <what was found>; <how to fix it>`.

`one_line` and `describe` keep user text in messages short and on one line (control
characters escaped), whatever the input holds.
"""
from __future__ import annotations

import itertools
import json
import math
import os
import re
from typing import Any, Callable, Dict, List, Optional, Tuple

import yaml

from factory_planning import limits

MAX_MESSAGE_CHARS = 600       # one refusal line, all of it readable in a terminal
_PLAIN = re.compile(r"[A-Za-z0-9_.\-]{1,40}")      # shown unquoted inside a list, as YAML does
# control characters, line separators and lone surrogates (undecodable bytes of argv or paths)
_CONTROL = re.compile("[\x00-\x1f\x7f-\x9f\u2028\u2029\ud800-\udfff]")


class InputError(Exception):
    """Input refused at a boundary; the message is one line meant for an operator.

    The library's input errors (`ScenarioError`, `PlanFormatError`, `CollaborationInputError`)
    derive from it, so a front end catches them all in one place (cogfactory: exit 2)."""

    def __init__(self, message: str):
        super().__init__(one_line(message))


def one_line(text: Any, limit: int = MAX_MESSAGE_CHARS) -> str:
    """`text` on one line: control characters escaped, at most `limit` characters."""
    text = _CONTROL.sub(lambda m: m.group(0).encode("unicode_escape").decode("ascii"),
                        str(text))
    return text if len(text) <= limit else text[:limit - 3] + "..."


def describe(value: Any, budget: int = 60) -> str:
    """A short, one-line description of a decoded value for messages: small values as
    written (strings quoted), large ones by kind and size. Never walks more than `budget`
    characters' worth of the value."""
    if value is None:
        return "nothing"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        if len(value) > budget:
            return f"{value[:budget // 2]!r}... ({len(value)} characters)"
        return one_line(repr(value))
    if isinstance(value, int):
        digits = len(str(abs(value))) if abs(value) < 10 ** 40 else None
        return str(value) if digits is not None else "an integer of more than 40 digits"
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, (list, tuple)):
        parts: List[str] = []
        used = 2
        for item in value[:12]:
            text = (item if isinstance(item, str) and _PLAIN.fullmatch(item)
                    else describe(item, max(8, budget - used)))
            used += len(text) + 2
            if used > budget:
                break
            parts.append(text)
        if len(parts) == len(value):
            return "[" + ", ".join(parts) + "]"
        return f"a list of {len(value)} items"
    if isinstance(value, dict):
        keys = [describe(k, 20) for k in itertools.islice(value, 4)]
        more = ", ..." if len(value) > 4 else ""
        return f"a map with key(s) {', '.join(keys)}{more}"
    return f"a {type(value).__name__}"


# -- files ------------------------------------------------------------------------------------

def read_bytes(path: str, max_bytes: int, what: str,
               error: Callable[[str], Exception] = InputError) -> bytes:
    """The file's bytes, refused past `max_bytes` (devices and pipes are read only that far)."""
    try:
        with open(path, "rb") as stream:
            data = stream.read(max_bytes + 1)
    except OSError as err:
        reason = err.strerror or type(err).__name__
        raise error(f"{path}: cannot read the {what} ({reason}); check the path") from None
    if len(data) > max_bytes:
        raise error(f"{path}: the {what} is larger than {max_bytes // (1024 * 1024)} MiB "
                    f"(limit {max_bytes} bytes); this is not a {what} the tools accept")
    return data


def decode_utf8(data: bytes, source: str,
                error: Callable[[str], Exception] = InputError) -> str:
    """Strict UTF-8 (a leading byte-order mark is dropped); a bad byte is named by line."""
    if data.startswith(b"\xef\xbb\xbf"):
        data = data[3:]
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as err:
        line = data.count(b"\n", 0, err.start) + 1
        column = err.start - (data.rfind(b"\n", 0, err.start) + 1) + 1
        raise error(f"{source}: line {line}, column {column}: byte 0x{data[err.start]:02x} is "
                    "not UTF-8; save the file as UTF-8 text") from None


def read_text(path: str, max_bytes: int, what: str, source: Optional[str] = None,
              error: Callable[[str], Exception] = InputError) -> str:
    return decode_utf8(read_bytes(path, max_bytes, what, error), source or path, error)


# -- YAML -------------------------------------------------------------------------------------

_Loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
_INT_TAG = "tag:yaml.org,2002:int"
_RESOLVER = yaml.resolver.Resolver()


def _where(mark: Any) -> str:
    return f"line {mark.line + 1}, column {mark.column + 1}" if mark is not None else \
        "unknown position"


def _scan_yaml(text: str, source: str, error: Callable[[str], Exception]) -> None:
    """Walk the YAML events once: refuse deep nesting, too many nodes, aliases, duplicate keys
    and over-long integer literals before any Python object is built."""
    # frames: [is_mapping, expecting_key, keys seen]
    frames: List[List[Any]] = []
    nodes = 0

    def fail(event: Any, problem: str, fix: str) -> None:
        raise error(f"{source}: {_where(event.start_mark)}: {problem}; {fix}")

    for event in yaml.parse(text, Loader=_Loader):
        if isinstance(event, (yaml.ScalarEvent, yaml.SequenceStartEvent,
                              yaml.MappingStartEvent, yaml.AliasEvent)):
            nodes += 1
            if nodes > limits.MAX_YAML_NODES:
                fail(event, f"more than {limits.MAX_YAML_NODES} values (limit "
                     f"{limits.MAX_YAML_NODES})", "split the factory into smaller files")
            if isinstance(event, yaml.AliasEvent):
                fail(event, f"YAML alias *{one_line(event.anchor, 40)}",
                     "write the value out instead of referring to an anchor")
            tag = None
            if isinstance(event, yaml.ScalarEvent):
                tag = event.tag if event.tag not in (None, "!") else _RESOLVER.resolve(
                    yaml.ScalarNode, event.value, event.implicit)
                if tag == _INT_TAG and len(event.value) > limits.MAX_INT_CHARS:
                    fail(event, f"an integer of {len(event.value)} digits (limit "
                         f"{limits.MAX_INT_CHARS})", "write a number of sensible size")
            if frames and frames[-1][0]:
                frame = frames[-1]
                if frame[1] and isinstance(event, yaml.ScalarEvent):
                    key = (tag, event.value)         # `a` and 'a' are one key, 1 and '1' two
                    if key in frame[2]:
                        fail(event, f"key {one_line(repr(event.value), 60)} appears twice in "
                             "one mapping", "keep one of them")
                    frame[2].add(key)
                frame[1] = not frame[1]
            if isinstance(event, (yaml.SequenceStartEvent, yaml.MappingStartEvent)):
                if len(frames) >= limits.MAX_NESTING_DEPTH:
                    fail(event, f"lists and maps nested more than {limits.MAX_NESTING_DEPTH} "
                         f"deep (limit {limits.MAX_NESTING_DEPTH})", "flatten the document")
                frames.append([isinstance(event, yaml.MappingStartEvent), True, set()])
        elif isinstance(event, (yaml.SequenceEndEvent, yaml.MappingEndEvent)):
            frames.pop()


def load_yaml(text: str, source: str, error: Callable[[str], Exception] = InputError) -> Any:
    """Parse YAML text after `_scan_yaml`; every YAML problem becomes one line by position."""
    try:
        _scan_yaml(text, source, error)
        return yaml.load(text, Loader=_Loader)
    except yaml.MarkedYAMLError as err:
        mark = err.problem_mark or err.context_mark
        problem = one_line(err.problem or err.context or "cannot parse", 200)
        raise error(f"{source}: {_where(mark)}: malformed YAML ({problem}); "
                    "fix the YAML syntax") from None
    except yaml.reader.ReaderError as err:
        line = text.count("\n", 0, err.position) + 1 if isinstance(err.position, int) else "?"
        code = err.character if isinstance(err.character, int) else ord(str(err.character)[:1]
                                                                          or "?")
        raise error(f"{source}: line {line}: character U+{code:04X} is not allowed in YAML "
                    "(control character); remove it") from None
    except yaml.YAMLError as err:
        raise error(f"{source}: malformed YAML ({one_line(err, 200)}); "
                    "fix the YAML syntax") from None
    except (ValueError, TypeError, OverflowError) as err:    # e.g. a timestamp of month 13
        raise error(f"{source}: a value cannot be read ({one_line(err, 200)}); "
                    "quote it or fix it") from None


# -- JSON -------------------------------------------------------------------------------------

_JSON_STRING = re.compile(r'"[^"\\]*(?:\\.[^"\\]*)*"', re.DOTALL)
_NOT_BRACKET = re.compile(r"[^\[\]{}]+")
_DEPTH_STEP = {"[": 1, "{": 1, "]": -1, "}": -1}


class _JsonRefusal(Exception):
    pass


def json_depth(text: str) -> int:
    """Nesting depth of JSON text (brackets outside strings), in linear time."""
    skeleton = _NOT_BRACKET.sub("", _JSON_STRING.sub("", text))
    return max(itertools.accumulate(map(_DEPTH_STEP.__getitem__, skeleton)), default=0)


def _json_int(text: str) -> int:
    if len(text.lstrip("-")) > limits.MAX_INT_CHARS:
        raise _JsonRefusal(f"an integer of {len(text.lstrip('-'))} digits (limit "
                           f"{limits.MAX_INT_CHARS}); write a number of sensible size")
    return int(text)


def _json_float(text: str) -> float:
    value = float(text)
    if not math.isfinite(value):
        raise _JsonRefusal(f"{one_line(text, 40)} is not a finite number; write a finite number")
    return value


def _json_constant(text: str) -> Any:
    raise _JsonRefusal(f"{text} is not a finite number (JSON has no {text}); write a finite "
                       "number")


def _json_object(pairs: List[Tuple[str, Any]]) -> Dict[str, Any]:
    result: Dict[str, Any] = {}
    for key, value in pairs:
        if key in result:
            raise _JsonRefusal(f"key {describe(key)} appears twice in one object; keep one of "
                               "them")
        result[key] = value
    return result


def load_json(text: str, source: str, error: Callable[[str], Exception] = InputError) -> Any:
    """Decode JSON text with the checks of this module; refusals name the source (and the line
    where the decoder knows it)."""
    depth = json_depth(text)
    if depth > limits.MAX_NESTING_DEPTH:
        raise error(f"{source}: lists and objects nested {depth} deep (limit "
                    f"{limits.MAX_NESTING_DEPTH}); flatten the document")
    try:
        return json.loads(text, parse_int=_json_int, parse_float=_json_float,
                          parse_constant=_json_constant, object_pairs_hook=_json_object)
    except json.JSONDecodeError as err:
        raise error(f"{source}: line {err.lineno}, column {err.colno}: malformed JSON "
                    f"({one_line(err.msg, 100)}); fix the JSON syntax") from None
    except _JsonRefusal as err:
        raise error(f"{source}: {err}") from None
    except RecursionError:      # unreachable after the depth check; kept as the last guard
        raise error(f"{source}: nested too deep; flatten the document") from None


def load_json_file(path: str, max_bytes: int, what: str,
                   error: Callable[[str], Exception] = InputError) -> Any:
    return load_json(read_text(path, max_bytes, what, error=error), path, error)


def check_writable(path: str, what: str,
                   error: Callable[[str], Exception] = InputError) -> None:
    """Refuse an output path before any work is done: its folder must exist and be writable,
    and the path must not be a folder."""
    folder = os.path.dirname(os.path.abspath(path))
    if os.path.isdir(path):
        raise error(f"{what} {path}: is a folder; give a file name")
    if not os.path.isdir(folder):
        raise error(f"{what} {path}: folder {folder} does not exist; create it first")
    if not os.access(folder, os.W_OK):
        raise error(f"{what} {path}: folder {folder} is not writable; choose another place")
