"""Error messages that name the command line's flags, not the library's parameters.

The library's ``ValueError`` names a parameter as the Python API spells it (``a0_mm_s2 = -1.0 is
out of range: must be finite and > 0``); at the command line the same message names the flag
(``--a0-mm-s2 = -1.0 ...``), found from the subcommand's argparse actions (dest -> option) and
from :data:`LIBRARY_FLAGS` for the names that are not a dest.
"""

from __future__ import annotations

import argparse
import re

#: Library parameter names that are not the dest of the flag that sets them: name -> the flags it
#: may come from, of which the one the user gave (else the first the command has) is named.
LIBRARY_FLAGS = {
    "step_days": ("--scan-step-days",),
    "out_dir": ("--out",),
    "parameters['catalogue']": ("--catalogue",),
    "depart": ("--depart",),
    "depart_days": ("--depart",),
    "arrive": ("--arrive",),
    "arrive_days": ("--arrive",),
    "target": ("--to", "--to-elements"),
    "departure": ("--from", "--from-elements"),
    "sail.alpha_max_deg": ("--alpha-max-deg",),
    "start_longitudes_deg": ("--longitudes-deg",),
    "v_km_s": ("--v-sw-km-s",),
}
#: A numpy scalar's repr, ``np.float64(1.5)``: a message shows the plain number.
_NUMPY_REPR = re.compile(r"\bnp\.(?:float|int|uint)\d*\(([^()]*)\)")


def flags_of(parser: argparse.ArgumentParser, args) -> tuple[dict, set]:
    """The flags of ``args.command``: (library or dest name -> flag, the names of the switches).

    Every option's dest names its first long option string (``origin`` -> ``--from``); the names of
    :data:`LIBRARY_FLAGS` name a flag of theirs that the command has.
    """
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))  # argparse has no public walk
    actions = [a for a in sub.choices[args.command]._actions if a.dest != "help"]
    flags, switches, by_option = {}, set(), {}
    for action in actions:
        options = [o for o in action.option_strings if o.startswith("--")]
        if not options:
            continue
        flags[action.dest] = options[0]
        if action.nargs == 0:
            switches.add(action.dest)
        by_option.update({o: action for o in options})
    for name, options in LIBRARY_FLAGS.items():
        present = [o for o in options if o in by_option]
        given = [o for o in present if getattr(args, by_option[o].dest, None) not in (None, False)]
        if present:
            flags[name] = (given or present)[0]
    return flags, switches


def with_flags(message: str, flags: dict, switches: set = frozenset()) -> str:
    """``message`` (a library's ``ValueError``) on one line, naming flags rather than parameters.

    The library names a parameter ``name = value`` (``a0_mm_s2 = -1.0 is out of range: ...``),
    a switch ``name=True`` and otherwise by its bare name: each of ``flags`` (name -> flag) is
    replaced by its flag, a name without an underscore only before `` = `` (``kappa``, ``nodes``
    and ``target`` are also plain words). A numpy scalar prints as its number.
    """
    text = _NUMPY_REPR.sub(r"\1", " ".join(message.split()))
    for name in sorted(flags, key=len, reverse=True):
        flag, word = flags[name], re.escape(name)
        start, end = r"(?<![\w./\\'\[-])", r"(?![\w\[(/\\-]|\.\w)"
        if name in switches:
            text = re.sub(start + word + r"=True" + end, flag, text)
        text = re.sub(start + word + end + r"(?= = )", flag, text)
        if "_" in name or "[" in name:
            text = re.sub(start + word + end + r"(?!=)", flag, text)
    return text
