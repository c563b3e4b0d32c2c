"""The one YAML loader for every file the project reads (vehicles, gains, scenarios, models, bag
metadata, MCAP channel metadata): plain data only, bounded in size, nesting and what errors echo.

A YAML file is untrusted input.  ``yaml.safe_load`` constructs no objects, but it does follow
anchors and aliases, and an alias is a reference: nine levels of ``&a [*b, *b, ...]`` in 1.7 KB
load instantly into a structure that *prints* as 10⁹ leaves, so the first error message that
echoes a value with ``repr`` (or any code that walks it, such as ``yaml.safe_dump``) ran for 51 s
and 2.9 GB to a MemoryError (issue 18, item 6).  None of the project's files needs anchors, so
:func:`load_text` refuses every anchor and alias, naming the line, before anything is
constructed; it also refuses documents deeper than :data:`MAX_DEPTH` (the composer recurses) and
texts longer than :data:`MAX_BYTES`.  :func:`brief` is the bounded ``repr`` for error messages.
"""

from __future__ import annotations

import os
import reprlib
from typing import Any

import yaml

#: Longest YAML text accepted [bytes].  The largest file under config/ is under 8 KB; bag metadata
#: lists one entry per topic.
MAX_BYTES = 1 << 20
#: Deepest nesting of mappings and sequences accepted (the project's files nest at most 4 deep).
MAX_DEPTH = 32

# libyaml's parser where present (fast, iterative); the pure-Python one otherwise
_LOADER: Any = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


class YamlRefused(yaml.YAMLError):
    """The text is valid YAML of a form the project does not accept (an anchor or alias, too deep,
    too long).  A ``yaml.YAMLError``, so callers that handle invalid YAML handle this too."""


def load_text(text: str) -> Any:
    """Parse one YAML document of plain data (what ``yaml.safe_load`` returns).

    Parameters
    ----------
    text : str
        The document.

    Returns
    -------
    object
        ``None``, a scalar, list or dict, as ``yaml.safe_load`` would return.

    Raises
    ------
    YamlRefused
        An anchor (``&x``), alias (``*x``, also in a merge key ``<<: *x``), nesting deeper than
        :data:`MAX_DEPTH` or a text longer than :data:`MAX_BYTES`; the message names the line.
    yaml.YAMLError
        Invalid YAML.
    """
    if len(text) > MAX_BYTES:
        raise YamlRefused(f"{len(text)} characters, more than the {MAX_BYTES} accepted")
    depth = 0
    # The event stream is checked before anything is composed: an alias never gets built.
    for event in yaml.parse(text, Loader=_LOADER):
        line = event.start_mark.line + 1 if event.start_mark is not None else 0
        if isinstance(event, yaml.AliasEvent):
            raise YamlRefused(f"line {line}: YAML aliases (*{event.anchor}) are not accepted")
        anchor = getattr(event, "anchor", None)  # scalars, sequences and mappings may carry one
        if anchor is not None:
            raise YamlRefused(f"line {line}: YAML anchors (&{anchor}) are not accepted")
        if isinstance(event, (yaml.MappingStartEvent, yaml.SequenceStartEvent)):
            depth += 1
            if depth > MAX_DEPTH:
                raise YamlRefused(f"line {line}: nested more than {MAX_DEPTH} levels deep")
        elif isinstance(event, (yaml.MappingEndEvent, yaml.SequenceEndEvent)):
            depth -= 1
    return yaml.load(text, Loader=_LOADER)  # noqa: S506 - a safe loader: no object construction


def read_text(path: str | os.PathLike[str]) -> str:
    """The text of a YAML file, read no further than :data:`MAX_BYTES` (a FIFO or a link to a
    device is not read forever).

    Raises
    ------
    YamlRefused
        The file is longer than :data:`MAX_BYTES`.
    OSError, UnicodeDecodeError
        Unreadable, or not UTF-8 text.
    """
    with open(path, encoding="utf-8") as f:
        text = f.read(MAX_BYTES + 1)
    if len(text) > MAX_BYTES:
        raise YamlRefused(f"longer than the {MAX_BYTES} characters accepted")
    return text


_BRIEF = reprlib.Repr()
_BRIEF.maxlevel = 3
_BRIEF.maxdict = 6
_BRIEF.maxlist = 6
_BRIEF.maxtuple = 6
_BRIEF.maxset = 6
_BRIEF.maxstring = 60
_BRIEF.maxlong = 40
_BRIEF.maxother = 60


#: Longest text :func:`brief` returns [characters].
BRIEF_MAX_CHARS = 200


def brief(value: Any) -> str:
    """``repr(value)`` cut to at most :data:`BRIEF_MAX_CHARS` characters (and, while it is built,
    to 6 items a level, 3 levels, 60 characters a string, so a huge value is never rendered
    whole; ``...`` marks a cut), for error messages that echo a value read from a file."""
    text = _BRIEF.repr(value)
    if len(text) > BRIEF_MAX_CHARS:
        text = text[: BRIEF_MAX_CHARS - 3] + "..."
    return text
