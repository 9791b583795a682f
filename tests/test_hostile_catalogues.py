"""Malformed and hostile catalogue files against the readers of esail_ocp.data.catalogues.

A reader given any file must return a Catalogue (with malformed records skipped and counted when
``skip_malformed=True``) or raise a ValueError whose message names the file: never another
exception type, never a hang, never a message that copies megabytes of the file. The first part
holds one test per kind of file that once failed that rule; the second generates malformed files
per reader with hypothesis (random bytes, truncations of a small valid file, fields of the wrong
type, huge fields, deep nesting, wrong encodings, empty files; gzip'd or not). The examples are
derandomised, so every run sees the same cases; the ``*_more_cases`` variants run more of them
under ``-m slow``.

The small valid files use the values of the shipped files (esail_ocp/data/): MPC records 0 (433
Eros) and 3 (1036 Ganymed) of mpc_nea_extended.json.gz with a "Distant Object" record (as in
tests/test_catalogues.py), GTOC5 lines 5 and 2003 of
gtoc5_ast_ephem.txt; the SBDB rows repeat the MPC values for Eros and a main-belt row for Ceres.
"""

from __future__ import annotations

import contextlib
import csv
import errno
import gzip
import io
import json
import math
import signal
import threading
from pathlib import Path

import pytest

from esail_ocp.cli import main
from esail_ocp.data import catalogues
from esail_ocp.data.catalogues import read_catalogue, read_gtoc5, read_mpc, read_sbdb
from esail_ocp.data.designations import MAX_NUMBER_DIGITS, parse_designation
from esail_ocp.data.table import Catalogue

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, example, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

# The default profile: derandomised, no example database (nothing is written to the tree); the
# slow one runs twenty times as many examples. Hypothesis's own deadline is off because it measures
# and reports only after an example has finished and fails on a loaded machine; each example runs
# under a hard time limit of its own instead (_time_limit), which interrupts a hang.
FAST = settings(
    derandomize=True,
    database=None,
    deadline=None,
    max_examples=30,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large, HealthCheck.large_base_example],
)
MORE = settings(FAST, max_examples=600)

# A case reads a file of at most a few hundred kilobytes: milliseconds (the whole shipped MPC
# file, 25.8 MB, reads in about 0.6 s). Five seconds is a hang, even on a loaded machine.
CASE_LIMIT_S = 5.0
# A message is one line naming the file, the place and the reason, with values shortened
# (esail_ocp.data.designations._shown): a few hundred characters besides the path.
MESSAGE_LIMIT = 1000

# -- small valid files ------------------------------------------------------------------------------

EROS = {
    "Number": "(433)", "Name": "Eros", "Principal_desig": "A898 PA", "Other_desigs": ["1956 PC"], "Epoch": 2461000.5,
    "a": 1.458121, "e": 0.222836, "i": 10.82847, "Node": 304.2701, "Peri": 178.92976, "M": 310.55432, "Orbit_type": "Amor",
}  # fmt: skip
GANYMED = {
    "Number": "(1036)", "Name": "Ganymed", "Principal_desig": "A924 UB", "Other_desigs": ["1952 BF", "1954 HH"],
    "Epoch": 2461000.5, "a": 2.6649688, "e": 0.5332133, "i": 26.68074, "Node": 215.44119, "Peri": 132.50313,
    "M": 97.59385, "Orbit_type": "Amor",
}  # fmt: skip
DISTANT = {  # not an NEA: excluded and counted
    "Principal_desig": "2016 XK24", "Epoch": 2461000.5, "a": 132.4433464, "e": 0.9904369, "i": 10.0, "Node": 10.0,
    "Peri": 10.0, "M": 1.0, "Orbit_type": "Distant Object",
}  # fmt: skip
MPC_RECORDS = [EROS, GANYMED, DISTANT]
MPC_KEYS = ("Number", "Name", "Principal_desig", "Other_desigs", "Epoch", "a", "e", "i", "Node", "Peri", "M", "Orbit_type")

SBDB_FIELDS = ["full_name", "a", "e", "i", "om", "w", "ma", "epoch", "class", "neo"]
SBDB_ROWS = [
    ["   433 Eros (A898 PA)", "1.458121", "0.222836", "10.82847", "304.2701", "178.92976", "310.55432", "2461000.5", "AMO", "Y"],
    ["     1 Ceres (A899 OF)", "2.7658", "0.0796", "10.588", "80.25", "73.3", "231.5", "2461000.5", "MBA", "N"],
]

GTOC5_HEADER = [
    "Epoch\ta\te\ti\tw\tNode\tM\tName",
    "(MJD)\t(AU)\t\t(deg)\t(deg)\t(deg)\t(deg)\t",
    "-----\t----------\t-----------\t----------\t-----------\t-----------\t-----------\t-----------------",
]
GTOC5_ROWS = [
    "55400\t1.45815287\t0.222828423\t10.8289895\t178.757943\t304.3704776\t55.6339111\t433 Eros",
    "55400\t1.89409198\t0.475195432\t36.3805891\t266.419495\t108.5360272\t128.7753441\t(2002 AT15)",
]


def _csv_text(rows) -> str:
    out = io.StringIO()
    csv.writer(out, lineterminator="\n").writerows(rows)
    return out.getvalue()


SEEDS = {
    "mpc": json.dumps(MPC_RECORDS),
    "sbdb_json": json.dumps({"fields": SBDB_FIELDS, "data": SBDB_ROWS}),
    "sbdb_csv": _csv_text([SBDB_FIELDS, *SBDB_ROWS]),
    "gtoc5": "\n".join(GTOC5_HEADER + GTOC5_ROWS) + "\n",
}
# The readers that take each seed's format (read_catalogue detects every one).
READERS = {
    "mpc": (read_mpc, read_catalogue),
    "sbdb_json": (read_sbdb, read_catalogue),
    "sbdb_csv": (read_sbdb, read_catalogue),
    "gtoc5": (read_gtoc5, read_catalogue),
}
ALL_READERS = (read_mpc, read_sbdb, read_gtoc5, read_catalogue)
SEED_READERS = [(seed, reader) for seed, readers in READERS.items() for reader in readers]
SEED_READER_IDS = [f"{seed}-{reader.__name__}" for seed, reader in SEED_READERS]


# -- the expectation --------------------------------------------------------------------------------


class _Hang(Exception):
    """A case ran past CASE_LIMIT_S (not a ValueError, so the check fails on it)."""


@contextlib.contextmanager
def _time_limit(seconds: float):
    """Interrupt the block after ``seconds`` with _Hang (SIGALRM: in the main thread only)."""
    if threading.current_thread() is not threading.main_thread() or not hasattr(signal, "setitimer"):
        yield
        return

    def stop(signum, frame):
        raise _Hang(f"the case ran past {seconds} s")

    previous = signal.signal(signal.SIGALRM, stop)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def _read_or_refuse(reader, path: Path, skip: bool) -> Catalogue | None:
    """Read ``path``; check a refusal's message or the catalogue returned. None if refused."""
    try:
        with _time_limit(CASE_LIMIT_S):
            cat = reader(path, skip_malformed=skip)
    except ValueError as exc:
        message = str(exc)
        assert str(path) in message, message
        assert len(message) <= MESSAGE_LIMIT + len(str(path)), message[:2000]
        return None
    assert isinstance(cat, Catalogue)
    el = cat.elements
    assert cat.n_bodies == len(el) >= 1
    assert all(isinstance(d, str) and d for d in el["designation"])
    for column in ("epoch_mjd", "a_au", "e", "i_deg", "node_deg", "argp_deg", "mean_anomaly_deg"):
        assert all(math.isfinite(v) for v in el[column]), column
    assert (el["a_au"] > 0).all() and ((el["e"] >= 0) & (el["e"] < 1)).all()
    assert ((el["i_deg"] >= 0) & (el["i_deg"] <= 180)).all()
    assert len(cat.rejected) == cat.skipped_malformed + cat.excluded_not_nea
    if not skip:
        assert cat.skipped_malformed == 0
    return cat


def _write(path: Path, content: bytes | str, gz: bool = False) -> Path:
    data = content.encode("utf-8", "surrogatepass") if isinstance(content, str) else content
    path.write_bytes(gzip.compress(data, mtime=0) if gz else data)
    return path


PLACEHOLDER = "@@hostile@@"


def _with_fragment(obj, fragment: str) -> str:
    """``obj`` as JSON, with the raw JSON text ``fragment`` where it holds PLACEHOLDER."""
    return json.dumps(obj).replace(json.dumps(PLACEHOLDER), fragment, 1)


@pytest.fixture(scope="module")
def workdir(tmp_path_factory) -> Path:
    """One folder for the module's generated files (hypothesis reruns a test in one function call)."""
    return tmp_path_factory.mktemp("hostile")


def _run_cli(argv: list) -> tuple[int, str]:
    """Run the esail-ocp command in-process: (exit status, stderr)."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main([str(a) for a in argv])
    return code, err.getvalue()


# -- files that once failed -------------------------------------------------------------------------


def test_the_small_valid_files_read(workdir):
    """The seeds the harness mutates are valid: each reader of their format returns the bodies."""
    for seed, reader in SEED_READERS:
        for gz in (False, True):
            cat = _read_or_refuse(reader, _write(workdir / f"valid-{seed}", SEEDS[seed], gz), skip=False)
            assert cat is not None and cat.n_bodies in (1, 2), (seed, reader)


NESTED = {
    "mpc": "[" * 100_000,
    "sbdb_json": '{"fields": ' + "[" * 100_000,
    "mpc_closed": "[" * 100_000 + "]" * 100_000,
}


@pytest.mark.parametrize("reader", (read_mpc, read_catalogue, read_sbdb), ids=lambda r: r.__name__)
@pytest.mark.parametrize("kind", sorted(NESTED))
def test_deeply_nested_json_is_not_a_catalogue(tmp_path, reader, kind):
    # json.loads recurses once per level: 100000 levels were a RecursionError naming no file
    path = _write(tmp_path / "nested.json", NESTED[kind])
    for skip in (False, True):
        with pytest.raises(ValueError, match="nested.json: "):
            reader(path, skip_malformed=skip)
    if reader is not read_sbdb or kind == "sbdb_json":
        with pytest.raises(ValueError, match="not a catalogue: its JSON nests lists or objects too deeply"):
            reader(path)


@pytest.mark.parametrize(
    "argv",
    [["nea", "--catalogue"], ["nea", "--skip-malformed", "--catalogue"], ["reproduce", "mqa2012-table2", "--catalogue"]],
    ids=["nea", "nea-skip", "reproduce"],
)
def test_the_command_line_refuses_a_deeply_nested_catalogue_naming_it(tmp_path, argv):
    path = _write(tmp_path / "nested.json", "[" * 100_000)
    extra = ["--out", tmp_path] if argv[0] == "reproduce" else []
    code, err = _run_cli([*argv, path, *extra])
    assert code == 2
    assert err.count("\n") == 1 and err.startswith("esail-ocp: error: ") and str(path) in err and "too deeply" in err


@pytest.mark.parametrize("value", [5, 1.5, True, {"a": 1}, [5], ["1956 PC", None]], ids=repr)
def test_mpc_other_desigs_of_the_wrong_type_is_a_malformed_record(tmp_path, value):
    path = _write(tmp_path / "nea.json", json.dumps([EROS, dict(GANYMED, Other_desigs=value)]))
    with pytest.raises(
        ValueError, match=r"nea.json: record 1 \(0-based\) \(1036 Ganymed\): Other_desigs = .* is not a list of strings"
    ):
        read_mpc(path)
    cat = read_mpc(path, skip_malformed=True)  # was a TypeError, with or without skipping
    assert cat.n_bodies == 1 and cat.skipped_malformed == 1 and list(cat.rejected["location"]) == [1]
    assert read_catalogue(path, skip_malformed=True).skipped_malformed == 1


@pytest.mark.parametrize(
    "key, value, reason",
    [
        ("Name", {"x": 1}, r"Name = \{'x': 1\} is not a string"),  # was read as "433 {'x': 1}"
        ("Name", 5, r"Name = 5 is not a string"),
        ("Name", ["Eros"], r"Name = \['Eros'\] is not a string"),
        ("Principal_desig", 1898, r"Principal_desig = 1898 is not a string"),
        ("Orbit_type", {"a": 1}, r"Orbit_type = \{'a': 1\} is not a string"),  # was excluded as "not an NEA class"
        ("Number", 433.0, r"Number = 433.0 is not a string or an integer"),  # was the name "433.0 Eros"
        ("Number", True, r"Number = True is not a string or an integer"),
    ],
    ids=lambda v: v if isinstance(v, str) and len(v) < 20 else repr(v)[:12],
)
def test_mpc_designation_fields_of_the_wrong_type_are_malformed(tmp_path, key, value, reason):
    path = _write(tmp_path / "nea.json", json.dumps([dict(EROS, **{key: value}), GANYMED]))
    with pytest.raises(ValueError, match=r"nea.json: record 0 \(0-based\).*: " + reason):
        read_mpc(path)
    cat = read_mpc(path, skip_malformed=True)
    assert cat.n_bodies == 1 and cat.skipped_malformed == 1 and cat.elements["designation"].tolist() == ["1036 Ganymed"]


def test_mpc_integer_number_is_still_read(tmp_path):
    # Number may be an integer (433) as well as the MPC's text "(433)"
    cat = read_mpc(_write(tmp_path / "nea.json", json.dumps([dict(EROS, Number=433)])))
    assert cat.elements["designation"].tolist() == ["433 Eros"]


@pytest.mark.parametrize("number", ["(99999999999999999999)", 10**30, "(" + "9" * 5000 + ")"], ids=["text", "int", "5000-digit"])
def test_a_minor_planet_number_too_long_is_a_malformed_record(tmp_path, number):
    # 20 digits overflowed the Int64 number column (OverflowError)
    path = _write(tmp_path / "nea.json", json.dumps([dict(EROS, Number=number), GANYMED]))
    with pytest.raises(ValueError, match=rf"nea.json: record 0 \(0-based\).*more than the {MAX_NUMBER_DIGITS} a minor-planet"):
        read_mpc(path)
    assert read_mpc(path, skip_malformed=True).skipped_malformed == 1
    with pytest.raises(ValueError, match="digits"):
        parse_designation("1234567890 Eros")


def test_json_integer_past_pythons_digit_limit_names_the_file(tmp_path):
    # Python refuses to convert more than 4300 digits: a ValueError that named no file
    path = _write(tmp_path / "nea.json", '[{"a": ' + "1" * 5000 + "}]")
    with pytest.raises(ValueError, match=r"nea.json: not a catalogue: .*4300"):
        read_mpc(path)


@pytest.mark.parametrize("reader", (read_sbdb, read_catalogue), ids=lambda r: r.__name__)
def test_a_csv_field_past_the_csv_limit_names_the_file_and_line(tmp_path, reader):
    # csv's field limit is 131072 characters: a longer field was a _csv.Error
    row = [*SBDB_ROWS[0][:7], "2" * 131_073, *SBDB_ROWS[0][8:]]
    path = _write(tmp_path / "sbdb.csv", _csv_text([SBDB_FIELDS, SBDB_ROWS[1], row]))
    for skip in (False, True):
        with pytest.raises(ValueError, match=r"sbdb.csv: line 3: not readable as CSV \(field larger than field limit"):
            reader(path, skip_malformed=skip)


@pytest.mark.parametrize("reader", ALL_READERS, ids=lambda r: r.__name__)
def test_a_gzip_of_nul_bytes_names_the_file(tmp_path, reader):
    # 300 MB of NULs failed as one CSV field past csv's limit; 140000 fail the same way
    path = _write(tmp_path / "nul.gz", b"\0" * 140_000, gz=True)
    with pytest.raises(ValueError, match="nul.gz"):
        reader(path)


def test_a_gzip_that_decompresses_past_the_limit_is_refused(tmp_path, monkeypatch):
    monkeypatch.setattr(catalogues, "MAX_CATALOGUE_BYTES", 2_000_000)
    small = _write(tmp_path / "ok.json.gz", SEEDS["mpc"], gz=True)
    assert read_mpc(small).n_bodies == 2  # under the limit: read as before
    bomb = _write(tmp_path / "bomb.json.gz", b"[" + b" " * 3_000_000 + b"]", gz=True)  # 3 MB in 3 kB
    assert bomb.stat().st_size < 10_000
    with pytest.raises(
        ValueError, match=r"bomb.json.gz: not a catalogue: it decompresses to more than MAX_CATALOGUE_BYTES = 2000000"
    ):
        read_catalogue(bomb)
    big = _write(tmp_path / "big.json", b"[" + b" " * 3_000_000 + b"]")
    with pytest.raises(ValueError, match=r"big.json: not a catalogue: the file has more than MAX_CATALOGUE_BYTES"):
        read_mpc(big)


def test_the_size_limit_leaves_room_for_the_shipped_catalogue():
    # the shipped MPC export decompresses to 25.8 MB (esail_ocp/data/mpc_nea_extended.json.gz)
    assert catalogues.MAX_CATALOGUE_BYTES >= 10 * 25_846_527


def _raise(exc: OSError):
    def fail(*args, **kwargs):
        raise exc

    return fail


@pytest.mark.parametrize(
    "method, exc",
    [
        ("read_bytes", OSError(errno.EIO, "Input/output error")),
        ("read_bytes", PermissionError(errno.EACCES, "Permission denied")),
        ("is_file", PermissionError(errno.EACCES, "Permission denied")),
    ],
    ids=["EIO", "EACCES", "EACCES-stat"],
)
def test_an_unreadable_catalogue_names_the_file(tmp_path, monkeypatch, method, exc):
    path = _write(tmp_path / "nea.json", SEEDS["mpc"])
    monkeypatch.setattr(Path, method, _raise(exc))
    for reader in (read_mpc, read_catalogue):
        with pytest.raises(type(exc), match=rf"catalogue file '{path}' could not be read: {exc.strerror}") as info:
            reader(path)
        assert info.value.errno == exc.errno  # the same error, with a message that says which file
    code, err = _run_cli(["nea", "--catalogue", path])
    assert code == 2 and err.count("\n") == 1 and f"catalogue file '{path}' could not be read" in err


def test_a_folder_given_as_the_catalogue_is_refused(tmp_path):
    with pytest.raises(ValueError, match=rf"path = '{tmp_path}' is not a file"):
        read_catalogue(tmp_path)
    code, err = _run_cli(["nea", "--catalogue", tmp_path])
    assert code == 2 and str(tmp_path) in err


def test_a_malformed_record_names_the_keyword_and_the_flag(tmp_path):
    path = _write(tmp_path / "nea.json", json.dumps([EROS, dict(GANYMED, e="x")]))
    with pytest.raises(ValueError, match="pass skip_malformed=True, or --skip-malformed to esail-ocp nea, to skip them"):
        read_mpc(path)
    code, err = _run_cli(["nea", "--catalogue", path])
    assert code == 2 and "--skip-malformed" in err


@pytest.mark.parametrize("field", ['"' + "x(" * 100_000 + '"', "[" * 900 + "]" * 900], ids=["long", "nested"])
def test_a_message_quotes_a_huge_value_shortened(tmp_path, field):
    # the message quoted the whole value: 200 kB on one line
    path = _write(tmp_path / "nea.json", _with_fragment([dict(EROS, a=PLACEHOLDER), GANYMED], field))
    with pytest.raises(ValueError, match=r"record 0 \(0-based\) \(433 Eros\): a = .*\.\.\..* is not a number") as info:
        read_mpc(path)
    assert len(str(info.value)) < MESSAGE_LIMIT
    name = "x(" * 100_000
    gtoc5 = _write(tmp_path / "ast.txt", "\n".join(GTOC5_HEADER + [GTOC5_ROWS[0][: -len("433 Eros")] + name]))
    with pytest.raises(ValueError, match="cannot parse designation") as info:
        read_gtoc5(gtoc5)
    assert len(str(info.value)) < MESSAGE_LIMIT


# -- the harness: generated malformed files ---------------------------------------------------------

# Designation texts near the rule's edges (esail_ocp.data.designations).
DESIGNATIONS = [
    "", " ", "(433)", "433", "(0)", "0", "Eros", "433 Eros", "(2002 AT15)", "2002 AT15", "433 (Eros)", "((433))",
    "(", ")", "9" * 20, "A898 PA", "5025 P-L", "2P/Encke", "\t", "\x00", "Éros", "\ud800",
]  # fmt: skip
# JSON text that json.dumps does not write: deep nesting, more digits than Python converts, huge
# strings, the non-standard constants json.loads accepts, a lone surrogate.
RAW_JSON = [
    "[" * 100_000, "[" * 990 + "]" * 990, '{"a":' * 2000 + "1" + "}" * 2000, "1" * 5000, "-" + "9" * 4400,
    "1e999", "-1e999", "NaN", "Infinity", "-Infinity", "-0", '"' + "x" * 300_000 + '"', '"' + "\\u0000" * 1000 + '"',
    '"\\ud800"', "true", "null", "[]", "{}", '"1e999"', '"nan"', '" 1.4 "',
]  # fmt: skip
# Text cells for the tab- and comma-separated files: the CSV field limit (131072) and past it,
# separators, quotes, line breaks, NUL, numbers that overflow or are not numbers.
TEXT_CELLS = [
    "x" * 131_072, "2" * 131_073, "\0" * 300_000, "", " ", "\t", ",", '"', '"""', "\r", "\n", "\r\n", "\0",
    "1e999", "nan", "-inf", "1" * 5000, "0x10", "1_000", "١٢٣", "1,5", "\ufeff1.4",
]  # fmt: skip

json_leaves = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(min_value=-(2**70), max_value=2**70),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=20),
    st.sampled_from(DESIGNATIONS),
)


def _containers(inner):
    return st.one_of(st.lists(inner, max_size=3), st.dictionaries(st.text(max_size=6), inner, max_size=3))


json_values = st.recursive(json_leaves, _containers, max_leaves=8)
json_fragments = st.one_of(json_values.map(json.dumps), st.sampled_from(RAW_JSON))
text_cells = st.one_of(st.text(max_size=24), st.sampled_from(TEXT_CELLS + DESIGNATIONS))
# (gzip'd, skip_malformed): every file is tried plain and gzip'd, read strictly and skipping
modes = st.tuples(st.booleans(), st.booleans())


def _check_file(reader, path: Path, content, mode) -> Catalogue | None:
    gz, skip = mode
    return _read_or_refuse(reader, _write(path, content, gz), skip)


def _fast_and_slow(parametrize, strategies: dict, case, examples=()):
    """The default test of ``case`` (FAST, with the ``examples`` that once failed) and its slow variant (MORE)."""
    fast = given(**strategies)(case)
    for known in examples:
        fast = known(fast)
    return parametrize(FAST(fast)), pytest.mark.slow(parametrize(MORE(given(**strategies)(case))))


_readers = pytest.mark.parametrize("reader", ALL_READERS, ids=lambda r: r.__name__)
_seeds = pytest.mark.parametrize("seed, reader", SEED_READERS, ids=SEED_READER_IDS)

# Random bytes, bare or after the first bytes of a format, so that the readers get past detection.
PREFIXES = [
    b"",
    b"[",
    b"[{",
    b"{",
    b'{"fields": ',
    b"Epoch",
    "\n".join(GTOC5_HEADER).encode(),
    b"full_name,a,e,i,om,w,ma,epoch\n",
]
random_files = st.tuples(st.sampled_from(PREFIXES), st.binary(max_size=600)).map(lambda t: t[0] + t[1])


def _random_bytes_case(workdir, reader, data, mode):
    _check_file(reader, workdir / "random.bin", data, mode)


test_random_bytes_are_read_or_refused, test_random_bytes_are_read_or_refused_more_cases = _fast_and_slow(
    _readers, dict(data=random_files, mode=modes), _random_bytes_case
)


# Truncations of a valid file: plain, gzip'd after the cut, or a gzip stream cut short.
def _truncated_case(workdir, seed, reader, fraction, how, skip):
    data = SEEDS[seed].encode()
    if how == "cut of gzip":
        data = gzip.compress(data, mtime=0)
    _check_file(reader, workdir / "truncated", data[: int(len(data) * fraction)], (how == "gzip of cut", skip))


test_truncated_files_are_read_or_refused, test_truncated_files_are_read_or_refused_more_cases = _fast_and_slow(
    _seeds,
    dict(fraction=st.floats(0, 1), how=st.sampled_from(["plain", "gzip of cut", "cut of gzip"]), skip=st.booleans()),
    _truncated_case,
)

# Where a JSON fragment goes: the whole file, a record, one of a record's keys (MPC); the fields,
# a field name, the data, a row, a cell (SBDB).
mpc_places = st.one_of(
    st.just(("file",)),
    st.tuples(st.just("record"), st.integers(0, 2)),
    st.tuples(st.just("key"), st.integers(0, 2), st.sampled_from(MPC_KEYS + ("Semilatus_rectum",))),
)
sbdb_places = st.one_of(
    st.sampled_from([("file",), ("fields",), ("data",)]),
    st.tuples(st.just("field"), st.integers(0, len(SBDB_FIELDS) - 1)),
    st.tuples(st.just("row"), st.integers(0, 1)),
    st.tuples(st.just("cell"), st.integers(0, 1), st.integers(0, len(SBDB_FIELDS) - 1)),
)


def _mpc_swapped(place, fragment: str) -> str:
    records = [dict(r) for r in MPC_RECORDS]
    if place[0] == "file":
        return fragment
    if place[0] == "record":
        records[place[1]] = PLACEHOLDER
    else:
        records[place[1]][place[2]] = PLACEHOLDER
    return _with_fragment(records, fragment)


def _sbdb_swapped(place, fragment: str) -> str:
    obj = {"fields": list(SBDB_FIELDS), "data": [list(r) for r in SBDB_ROWS]}
    kind = place[0]
    if kind == "file":
        return fragment
    if kind in ("fields", "data"):
        obj[kind] = PLACEHOLDER
    elif kind == "field":
        obj["fields"][place[1]] = PLACEHOLDER
    elif kind == "row":
        obj["data"][place[1]] = PLACEHOLDER
    else:
        obj["data"][place[1]][place[2]] = PLACEHOLDER
    return _with_fragment(obj, fragment)


def _typed(key: str, value) -> bool:
    """Whether an MPC designation or class field has a type the reader takes (None: absent)."""
    if value is None or type(value) is str:
        return True
    if key == "Number":
        return type(value) is int
    return key == "Other_desigs" and type(value) is list and all(type(v) is str for v in value)


def _mpc_swap_case(workdir, reader, place, fragment, mode):
    cat = _check_file(reader, workdir / "mpc.json", _mpc_swapped(place, fragment), mode)
    if cat is not None and place[0] == "key" and place[2] in ("Number", "Name", "Principal_desig", "Other_desigs", "Orbit_type"):
        try:
            value = json.loads(fragment)
        except (ValueError, RecursionError):
            return
        if not _typed(place[2], value):  # such a record is malformed, never read as "433 {'x': 1}"
            assert place[1] in cat.rejected["location"].tolist(), (place, fragment)


def _sbdb_swap_case(workdir, reader, place, fragment, mode):
    _check_file(reader, workdir / "sbdb.json", _sbdb_swapped(place, fragment), mode)


test_mpc_fields_of_any_type_are_read_or_refused, test_mpc_fields_of_any_type_are_read_or_refused_more_cases = _fast_and_slow(
    pytest.mark.parametrize("reader", READERS["mpc"], ids=lambda r: r.__name__),
    dict(place=mpc_places, fragment=json_fragments, mode=modes),
    _mpc_swap_case,
    examples=[
        example(place=("key", 0, "Other_desigs"), fragment="5", mode=(False, True)),
        example(place=("key", 1, "Name"), fragment='{"x": 1}', mode=(False, True)),
        example(place=("file",), fragment="[" * 100_000, mode=(False, False)),
    ],
)
test_sbdb_json_fields_of_any_type_are_read_or_refused, test_sbdb_json_fields_of_any_type_are_read_or_refused_more_cases = (
    _fast_and_slow(
        pytest.mark.parametrize("reader", READERS["sbdb_json"], ids=lambda r: r.__name__),
        dict(place=sbdb_places, fragment=json_fragments, mode=modes),
        _sbdb_swap_case,
    )
)

# The text formats: a cell replaced, a cell or line removed or repeated, two lines joined by a text.
text_changes = st.tuples(
    st.sampled_from(["replace cell", "drop cell", "add cell", "drop line", "repeat line", "join lines"]),
    st.integers(0, 5),
    st.integers(0, 10),
    text_cells,
)


def _edited(seed: str, change) -> str:
    edit, line, cell, text = change
    sep = "\t" if seed == "gtoc5" else ","
    lines = SEEDS[seed].rstrip("\n").split("\n")
    k = line % len(lines)
    cells = lines[k].split(sep)
    j = cell % len(cells)
    if edit == "replace cell":
        cells[j] = text
    elif edit == "drop cell":
        del cells[j]
    elif edit == "add cell":
        cells.insert(j, text)
    if edit.endswith("cell"):
        lines[k] = sep.join(cells)
    elif edit == "drop line":
        del lines[k]
    elif edit == "repeat line":
        lines.insert(k, lines[k])
    else:
        lines[k : k + 2] = [text.join(lines[k : k + 2])]
    return "\n".join(lines) + "\n"


def _text_edit_case(workdir, seed, reader, change, mode):
    _check_file(reader, workdir / "edited.txt", _edited(seed, change), mode)


_text_seeds = [(i, sr) for i, sr in zip(SEED_READER_IDS, SEED_READERS) if sr[0] in ("gtoc5", "sbdb_csv")]
test_text_cells_of_any_content_are_read_or_refused, test_text_cells_of_any_content_are_read_or_refused_more_cases = (
    _fast_and_slow(
        pytest.mark.parametrize("seed, reader", [sr for _, sr in _text_seeds], ids=[i for i, _ in _text_seeds]),
        dict(change=text_changes, mode=modes),
        _text_edit_case,
    )
)

# Nesting: lists or objects in one another, open or closed, as the file or in a record's field.
nestings = st.tuples(
    st.one_of(st.integers(1, 1200), st.sampled_from([2, 3, 4, 990, 1000, 1001, 100_000])),
    st.sampled_from(["open lists", "closed lists", "objects", "mixed"]),
    st.booleans(),
)


def _nesting_case(workdir, reader, nesting, mode):
    depth, shape, inside = nesting
    text = {
        "open lists": "[" * depth,
        "closed lists": "[" * depth + "]" * depth,
        "objects": '{"a":' * depth + "1" + "}" * depth,
        "mixed": "[" + "{" * depth,
    }[shape]
    if inside:  # the file is then a list of records
        text = _mpc_swapped(("key", 0, "Name"), text)
    _check_file(reader, workdir / "nested.json", text, mode)


test_nested_json_is_read_or_refused, test_nested_json_is_read_or_refused_more_cases = _fast_and_slow(
    _readers,
    dict(nesting=nestings, mode=modes),
    _nesting_case,
    examples=[example(nesting=(100_000, shape, False), mode=(False, False)) for shape in ("open lists", "closed lists")],
)

# Wrong encodings: the valid file, with a name that is not ASCII, in another encoding; and bytes
# of it overwritten.
ENCODINGS = ["utf-8", "utf-8-sig", "utf-16", "utf-16-be", "utf-32", "latin-1", "cp1252", "cp500", "shift_jis"]


def _encoding_case(workdir, seed, reader, encoding, flips, mode):
    data = bytearray(SEEDS[seed].replace("Eros", "Éros").encode(encoding, "replace"))
    for position, byte in flips:
        data[position % len(data)] = byte
    _check_file(reader, workdir / "encoded", bytes(data), mode)


test_wrong_encodings_are_read_or_refused, test_wrong_encodings_are_read_or_refused_more_cases = _fast_and_slow(
    _seeds,
    dict(
        encoding=st.sampled_from(ENCODINGS),
        flips=st.lists(st.tuples(st.integers(0, 10_000), st.integers(0, 255)), max_size=4),
        mode=modes,
    ),
    _encoding_case,
)

EMPTY = {
    "empty": b"",
    "blank": b" \n\t\r\n",
    "bom": b"\xef\xbb\xbf",
    "bom list": b"\xef\xbb\xbf[]",
    "list": b"[]",
    "object": b"{}",
    "null": b"null",
    "list of null": b"[null]",
    "list of list": b"[[]]",
    "empty sbdb": b'{"fields": [], "data": []}',
    "sbdb no data": json.dumps({"fields": SBDB_FIELDS}).encode(),
    "sbdb no rows": json.dumps({"fields": SBDB_FIELDS, "data": []}).encode(),
    "gtoc5 first line": b"Epoch\n",
    "gtoc5 header": "\n".join(GTOC5_HEADER).encode(),
    "csv header": _csv_text([SBDB_FIELDS]).encode(),
    "gzip of nothing": gzip.compress(b"", mtime=0),
    "gzip magic": b"\x1f\x8b",
    "gzip header": gzip.compress(b"[]", mtime=0)[:10],
}


@_readers
@pytest.mark.parametrize("content", list(EMPTY.values()), ids=list(EMPTY))
def test_empty_files_are_refused(tmp_path, reader, content):
    for skip in (False, True):
        assert _read_or_refuse(reader, _write(tmp_path / "empty.dat", content), skip) is None
