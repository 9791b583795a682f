"""NEA catalogue readers: the shipped GTOC5 and MPC files read whole, spot values against the files'
own text, the designation rule, and malformed input (esail_ocp.data: catalogues, designations,
validation, table).

The counts are those of esail_ocp/data/README.md: GTOC5 7075 bodies (5656 at MJD 55400, the oldest
at MJD 44222); MPC 40874 records of which 3 are Orbit_type "Distant Object" (not NEAs) and 40813
at JD 2461000.5.

Element values are compared with tolerance 0: the readers parse each decimal in the file with
float(), which rounds correctly, so the same decimal written here gives the same double. The only
arithmetic is JD -> MJD (JD - 2400000.5), exact for the epochs used (x.5 JD, well inside 2^53).
"""

from __future__ import annotations

import gzip
import json
import time
from importlib import resources

import numpy as np
import pandas as pd
import pytest

from esail_ocp.data.catalogues import (
    MPC_ACKNOWLEDGEMENT,
    SHIPPED,
    read_catalogue,
    read_gtoc5,
    read_mpc,
    read_sbdb,
)
from esail_ocp.data.designations import Designation, parse_designation
from esail_ocp.data.table import COLUMNS, Catalogue

GTOC5_HEADER = (
    "Epoch\ta         \te          \ti         \tw          \tNode       \tM          \tName\n"
    "(MJD)\t(AU)      \t           \t(deg)     \t(deg)      \t(deg)      \t(deg)      \t\n"
    "-----\t----------\t-----------\t----------\t-----------\t-----------\t-----------\t-----------------\n"
)

# gtoc5_ast_ephem.txt, by 1-based line number (tabs shown as spaces):
GTOC5_LINES = {
    5: "55400 1.45815287 0.222828423 10.8289895 178.757943 304.3704776 55.6339111 433 Eros",
    8: "55400 2.66431285 0.53408694 26.6921669 132.5549409 215.5548468 268.0253554 1036 Ganymed",
    103: "55400 2.14324052 0.436817892 7.9137147 335.6450583 14.1915637 121.6536428 5646 (1990 TR)",
    409: "55400 0.9223399 0.191110298 3.3317359 126.418617 204.4320062 202.4952515 99942 Apophis",
    2003: "55400 1.89409198 0.475195432 36.3805891 266.419495 108.5360272 128.7753441 (2002 AT15)",
}

# mpc_nea_extended.json.gz, by 0-based record index (the keys used; the records hold more):
MPC_RECORDS = {
    0: {
        "Number": "(433)",
        "Name": "Eros",
        "Principal_desig": "A898 PA",
        "Other_desigs": ["1956 PC"],
        "Epoch": 2461000.5,
        "a": 1.458121,
        "e": 0.222836,
        "i": 10.82847,
        "Node": 304.2701,
        "Peri": 178.92976,
        "M": 310.55432,
        "Orbit_type": "Amor",
    },
    3: {
        "Number": "(1036)",
        "Name": "Ganymed",
        "Principal_desig": "A924 UB",
        "Other_desigs": ["1952 BF", "1954 HH"],
        "Epoch": 2461000.5,
        "a": 2.6649688,
        "e": 0.5332133,
        "i": 26.68074,
        "Node": 215.44119,
        "Peri": 132.50313,
        "M": 97.59385,
        "Orbit_type": "Amor",
    },
    404: {
        "Number": "(99942)",
        "Name": "Apophis",
        "Principal_desig": "2004 MN4",
        "Epoch": 2461000.5,
        "a": 0.9223803,
        "e": 0.1911663,
        "i": 3.34096,
        "Node": 203.89965,
        "Peri": 126.67283,
        "M": 312.80547,
        "Orbit_type": "Aten",
    },
    38861: {
        "Number": "(401925)",
        "Principal_desig": "2002 AT15",
        "Epoch": 2461000.5,
        "a": 1.8939372,
        "e": 0.4752488,
        "i": 36.3813,
        "Node": 108.39526,
        "Peri": 266.51127,
        "M": 86.34042,
        "Orbit_type": "Apollo",
    },
}

ELEMENT_COLUMNS = ("a_au", "e", "i_deg", "node_deg", "argp_deg", "mean_anomaly_deg")


# gtoc5: the GTOC5 catalogue, a fixture of tests/conftest.py
_MPC_READ_CPU_S: list[float] = []


@pytest.fixture(scope="module")
def mpc() -> Catalogue:
    """The MPC catalogue, its read timed (this module's own, in place of tests/conftest.py's)."""
    start = time.process_time()
    cat = read_catalogue("mpc")
    _MPC_READ_CPU_S.append(time.process_time() - start)
    return cat


@pytest.fixture(scope="module")
def mpc_raw() -> list:
    return json.loads(gzip.decompress(resources.files("esail_ocp").joinpath("data", SHIPPED["mpc"]).read_bytes()))


# ---------------------------------------------------------------------------------------------
# The shipped files, read whole


def test_gtoc5_every_row_is_read(gtoc5):
    assert gtoc5.format == "gtoc5" and gtoc5.source == "gtoc5"
    assert gtoc5.n_bodies == 7075  # data README: 7075 objects
    assert gtoc5.skipped_malformed == 0 and gtoc5.excluded_not_nea == 0 and gtoc5.rejected.empty
    assert tuple(gtoc5.elements.columns) == COLUMNS
    epochs = gtoc5.elements["epoch_mjd"]
    assert (epochs == 55400.0).sum() == 5656 and epochs.min() == 44222.0  # data README
    assert "MIT" in gtoc5.notice and "gtoc5_ast_ephem.LICENSE" in gtoc5.notice


def test_mpc_every_record_is_read(mpc):
    assert mpc.format == "mpc" and mpc.source == "mpc"
    # data README: 40874 records, of which 3 are Orbit_type "Distant Object" (not NEAs)
    assert mpc.n_bodies == 40871 and mpc.excluded_not_nea == 3 and mpc.skipped_malformed == 0
    assert mpc.n_bodies + mpc.excluded_not_nea == 40874
    assert list(mpc.rejected["designation"]) == ["2016 XK24", "2017 UR52", "2019 EJ3"]
    assert mpc.rejected["reason"].str.contains("Distant Object").all()
    assert tuple(mpc.elements.columns) == COLUMNS
    # data README: 40813 records at JD 2461000.5; the 3 Distant Objects are among them
    assert (mpc.elements["epoch_mjd"] == 61000.0).sum() == 40813 - 3
    assert set(mpc.elements["orbit_class"]) == {"Atira", "Aten", "Apollo", "Amor"}
    assert mpc.notice == MPC_ACKNOWLEDGEMENT


def test_mpc_acknowledgement_is_the_readme_text():
    readme = resources.files("esail_ocp").joinpath("data", "README.md").read_text(encoding="utf-8")
    assert MPC_ACKNOWLEDGEMENT in " ".join(readme.split())


def test_mpc_reading_is_fast(mpc):
    # About 1.2 s of CPU (0.6 s of it gzip and json); CPU time, not wall time, so that a loaded
    # machine does not fail it. The bound catches a regression to per-record pandas work.
    assert _MPC_READ_CPU_S[0] < 4.0


def test_columns_and_types(gtoc5, mpc):
    for cat in (gtoc5, mpc):
        df = cat.elements
        assert str(df["number"].dtype) == "Int64"
        for column in ("epoch_mjd", *ELEMENT_COLUMNS):
            assert df[column].dtype == np.float64
        assert np.isfinite(df[list(ELEMENT_COLUMNS)].to_numpy()).all()
        assert ((df["e"] >= 0) & (df["e"] < 1) & (df["a_au"] > 0)).all()
        assert df["designation"].map(type).eq(str).all()
    assert gtoc5.elements["orbit_class"].isna().all()
    unnumbered = gtoc5.get("2002 AT15")
    assert unnumbered["number"] is pd.NA and unnumbered["name"] is None


def test_to_dataframe_is_a_copy(gtoc5):
    df = gtoc5.to_dataframe()
    df.loc[0, "a_au"] = -1.0
    assert gtoc5.elements.loc[0, "a_au"] == 2.6932634  # line 4: 14790 Beletskij


# ---------------------------------------------------------------------------------------------
# Spot values against the files' own text


def test_cited_gtoc5_lines_are_the_file():
    lines = resources.files("esail_ocp").joinpath("data", SHIPPED["gtoc5"]).read_text().split("\n")
    for lineno, text in GTOC5_LINES.items():
        assert " ".join(lines[lineno - 1].split()) == text


def test_cited_mpc_records_are_the_file(mpc_raw):
    for index, record in MPC_RECORDS.items():
        raw = mpc_raw[index]
        assert {key: raw.get(key) for key in record} == record


@pytest.mark.parametrize("lineno", sorted(GTOC5_LINES))
def test_gtoc5_spot_values(gtoc5, lineno):
    epoch, a, e, i, w, node, m, *name = GTOC5_LINES[lineno].split()
    row = gtoc5.get(" ".join(name))
    # Tolerance 0: the same decimals parsed the same way. w comes before Node in the file.
    expected = dict(epoch_mjd=epoch, a_au=a, e=e, i_deg=i, argp_deg=w, node_deg=node, mean_anomaly_deg=m)
    assert {k: row[k] for k in expected} == {k: float(v) for k, v in expected.items()}


@pytest.mark.parametrize("index", sorted(MPC_RECORDS))
def test_mpc_spot_values(mpc, index):
    r = MPC_RECORDS[index]
    row = mpc.get(r["Principal_desig"])
    assert row["number"] == int(r["Number"].strip("()"))
    assert row["name"] == r.get("Name") and row["provisional"] == r["Principal_desig"]
    assert row["orbit_class"] == r["Orbit_type"]
    assert row["epoch_mjd"] == r["Epoch"] - 2400000.5  # exact: x.5 JD
    expected = dict(a_au=r["a"], e=r["e"], i_deg=r["i"], node_deg=r["Node"], argp_deg=r["Peri"], mean_anomaly_deg=r["M"])
    assert {k: row[k] for k in expected} == expected  # tolerance 0: the JSON numbers themselves


def test_argp_and_node_are_not_swapped(gtoc5, mpc):
    eros = gtoc5.get("433 Eros")  # line 5: w = 178.757943, Node = 304.3704776
    assert eros["argp_deg"] == 178.757943 and eros["node_deg"] == 304.3704776
    eros = mpc.get("433 Eros")  # record 0: Peri 178.92976, Node 304.2701, Epoch 2461000.5
    assert eros["argp_deg"] == 178.92976 and eros["node_deg"] == 304.2701
    assert eros["epoch_mjd"] == 61000.0


# ---------------------------------------------------------------------------------------------
# The designation rule


@pytest.mark.parametrize("query", ["433 Eros", "433", "(433)", "Eros", "eros", "  433   EROS ", "(433) Eros"])
def test_eros_found_in_both_files(gtoc5, mpc, query):
    for cat in (gtoc5, mpc):
        assert cat.get(query)["designation"] == "433 Eros"


@pytest.mark.parametrize("query", ["2002 AT15", "(2002 AT15)", "2002 at15"])
def test_provisional_designation_found_in_both_files(gtoc5, mpc, query):
    g, m = gtoc5.get(query), mpc.get(query)
    assert g["designation"] == "2002 AT15" and g["number"] is pd.NA  # GTOC5 writes (2002 AT15)
    assert m["designation"] == "401925 (2002 AT15)" and m["number"] == 401925
    assert g["provisional"] == m["provisional"] == "2002 AT15"
    assert parse_designation(query).number is None  # not number 2002 named "AT15"


def test_number_with_provisional(gtoc5, mpc):
    for cat in (gtoc5, mpc):
        assert cat.get("5646 (1990 TR)")["designation"] == "5646 (1990 TR)"
        assert cat.get("1990 TR")["number"] == 5646


def test_parts_must_agree_where_known(gtoc5, mpc):
    assert gtoc5.find("433 Ganymed").empty and mpc.find("433 Ganymed").empty
    # The MPC knows Eros's provisional designation (A898 PA); the GTOC5 file does not.
    assert mpc.get("433 (A898 PA)")["name"] == "Eros"
    assert mpc.find("433 (1990 TR)").empty
    assert gtoc5.get("433 (1990 TR)")["name"] == "Eros"


def test_old_style_survey_and_other_designations(gtoc5, mpc):
    assert mpc.get("A898 PA")["designation"] == "433 Eros"
    assert mpc.get("1956 PC")["designation"] == "433 Eros"  # MPC Other_desigs
    assert gtoc5.get("5025 P-L")["designation"] == "5025 P-L"
    assert mpc.get("5025 P-L")["designation"] == "306367 Nut"  # numbered and named since
    assert mpc.get("1036 Ganymed")["argp_deg"] == 132.50313
    assert gtoc5.get("apophis")["number"] == 99942


def test_get_not_found_names_the_query(gtoc5):
    with pytest.raises(ValueError, match=r"'Vesta'.*no body"):
        gtoc5.get("Vesta")
    assert gtoc5.find("Vesta").empty and list(gtoc5.find("Vesta").columns) == list(COLUMNS)
    with pytest.raises(ValueError, match="query"):
        gtoc5.get("   ")


def test_get_ambiguous_lists_the_candidates(tmp_path):
    path = tmp_path / "twice.txt"
    path.write_text(GTOC5_HEADER + _gtoc5_row(epoch="55400") + _gtoc5_row(epoch="44222"))
    cat = read_gtoc5(path)
    assert len(cat.find("Eros")) == 2
    with pytest.raises(ValueError, match=r"'Eros' is ambiguous.*2 bodies.*433 Eros \(epoch MJD 55400\).*44222"):
        cat.get("Eros")


@pytest.mark.parametrize(
    "text, expected",
    [
        ("433 Eros", Designation(433, "Eros", None)),
        ("(433)", Designation(433, None, None)),
        ("433", Designation(433, None, None)),
        ("Eros", Designation(None, "Eros", None)),
        ("2002 AT15", Designation(None, None, "2002 AT15")),
        ("(2002 AT15)", Designation(None, None, "2002 AT15")),
        ("5646 (1990 TR)", Designation(5646, None, "1990 TR")),
        ("   433 Eros (A898 PA)", Designation(433, "Eros", "A898 PA")),  # SBDB full_name
        ("       (2002 AT15)", Designation(None, None, "2002 AT15")),
        ("401925 (2002 AT15)", Designation(401925, None, "2002 AT15")),
        ("(5025 P-L)", Designation(None, None, "5025 P-L")),
        ("2010 T-1", Designation(None, None, "2010 T-1")),
        ("3552 Don Quixote", Designation(3552, "Don Quixote", None)),
        ("594913 'Aylo'chaxnim", Designation(594913, "'Aylo'chaxnim", None)),
    ],
)
def test_parse_designation(text, expected):
    assert parse_designation(text) == expected


def test_designation_labels():
    assert parse_designation("(433) Eros (A898 PA)").label == "433 Eros"
    assert parse_designation("(401925) (2002 AT15)").label == "401925 (2002 AT15)"
    assert parse_designation("(2002 AT15)").label == "2002 AT15"


@pytest.mark.parametrize("text", ["", "   ", "(Eros)", "433 Eros (XYZ)", "433 123", "0", 433, None])
def test_parse_designation_rejects(text):
    with pytest.raises(ValueError):
        parse_designation(text)


# ---------------------------------------------------------------------------------------------
# Malformed input (small files)


def _gtoc5_row(
    epoch="55400",
    a="1.45815287",
    e="0.222828423",
    i="10.8289895",
    w="178.757943",
    node="304.3704776",
    m="55.6339111",
    name="433 Eros",
) -> str:
    return "\t".join([epoch, a, e, i, w, node, m, name]) + "\n"


def _gtoc5_file(tmp_path):
    path = tmp_path / "ast.txt"
    path.write_text(
        GTOC5_HEADER
        + _gtoc5_row()  # line 4
        + _gtoc5_row(a="1.4x", name="1036 Ganymed")  # line 5: not a number
        + _gtoc5_row(name="5646 (1990 TR)").replace("\t55.6339111", "")  # line 6: 7 columns
        + _gtoc5_row(e="1.2", name="99942 Apophis")  # line 7: hyperbolic
        + _gtoc5_row(name="(2002 AT15)")  # line 8
    )
    return path


def test_gtoc5_malformed_line_names_file_and_line(tmp_path):
    path = _gtoc5_file(tmp_path)
    with pytest.raises(ValueError, match=rf"{path}: line 5 \(1036 Ganymed\): a\(AU\) = '1.4x' is not a number"):
        read_gtoc5(path)


def test_gtoc5_skip_malformed_counts_them(tmp_path):
    cat = read_gtoc5(_gtoc5_file(tmp_path), skip_malformed=True)
    assert cat.n_bodies == 2 and cat.skipped_malformed == 3 and cat.excluded_not_nea == 0
    assert list(cat.elements["designation"]) == ["433 Eros", "2002 AT15"]
    assert list(cat.rejected["location"]) == [5, 6, 7]
    reasons = list(cat.rejected["reason"])
    assert "not a number" in reasons[0] and "7 tab-separated columns" in reasons[1] and "[0, 1)" in reasons[2]
    assert cat.rejected["designation"].tolist() == ["1036 Ganymed", None, "99942 Apophis"]


@pytest.mark.parametrize(
    "row, reason",
    [
        (_gtoc5_row(name="5646 (1990 TR)").replace("\t55.6339111", ""), r"line 4: 7 tab-separated columns, expected 8"),
        (_gtoc5_row(e="1.0"), r"line 4 \(433 Eros\): e = '1.0' is out of range: must be in \[0, 1\)"),
        (_gtoc5_row(i="181"), r"i\(deg\) = '181' is out of range"),
        (_gtoc5_row(a="-1"), r"a\(AU\) = '-1' is out of range: must be > 0"),
        (_gtoc5_row(m="nan"), r"M\(deg\) = 'nan' is not finite"),
        (_gtoc5_row(node=""), r"Node\(deg\) is missing"),
        (_gtoc5_row(name="433 (Eros)"), r"line 4: cannot parse designation '433 \(Eros\)'"),
    ],
    ids=["columns", "e", "i", "a", "M", "Node", "name"],
)
def test_gtoc5_each_kind_of_malformed_row(tmp_path, row, reason):
    path = tmp_path / "one.txt"
    path.write_text(GTOC5_HEADER + row + _gtoc5_row(name="(2002 AT15)"))
    with pytest.raises(ValueError, match=reason):
        read_gtoc5(path)
    assert read_gtoc5(path, skip_malformed=True).skipped_malformed == 1


def _mpc_records() -> list:
    eros = dict(MPC_RECORDS[0], Semilatus_rectum=0.6928584)  # the wrong field is ignored
    at15 = {k: v for k, v in MPC_RECORDS[38861].items() if k != "a"}
    distant = {
        "Principal_desig": "2016 XK24",
        "Epoch": 2461000.5,
        "a": 132.4433464,
        "e": 0.9904369,
        "i": 10.0,
        "Node": 10.0,
        "Peri": 10.0,
        "M": 1.0,
        "Orbit_type": "Distant Object",
    }
    return [eros, at15, distant]


@pytest.mark.parametrize("gzipped, name", [(False, "nea.json"), (True, "nea.json.gz"), (True, "nea.json")])
def test_mpc_missing_field_names_index_and_designation(tmp_path, gzipped, name):
    data = json.dumps(_mpc_records()).encode()
    path = tmp_path / name
    path.write_bytes(gzip.compress(data) if gzipped else data)  # gzip found by magic bytes, not suffix
    with pytest.raises(ValueError, match=rf"{name}: record 1 \(0-based\) \(401925 \(2002 AT15\)\): a is missing"):
        read_mpc(path)
    cat = read_mpc(path, skip_malformed=True)
    assert cat.n_bodies == 1 and cat.skipped_malformed == 1 and cat.excluded_not_nea == 1
    assert list(cat.rejected["location"]) == [1, 2]
    assert cat.get("Eros")["a_au"] == 1.458121 and cat.notice == MPC_ACKNOWLEDGEMENT
    assert read_catalogue(path, skip_malformed=True).format == "mpc"


def test_mpc_not_a_record(tmp_path):
    path = tmp_path / "nea.json"
    path.write_text(json.dumps([MPC_RECORDS[0], "junk", dict(MPC_RECORDS[3], e="x")]))
    cat = read_mpc(path, skip_malformed=True)
    assert cat.n_bodies == 1 and cat.skipped_malformed == 2
    assert list(cat.rejected["reason"]) == ["not a JSON object: str", "e = 'x' is not a number"]


SBDB_FIELDS = ["full_name", "a", "e", "i", "om", "w", "ma", "epoch", "class", "neo"]
SBDB_EROS = [
    "   433 Eros (A898 PA)",
    "1.458121",
    "0.222836",
    "10.82847",
    "304.2701",
    "178.92976",
    "310.55432",
    "2461000.5",
    "AMO",
    "Y",
]  # values of the MPC record 0
SBDB_CERES = ["     1 Ceres (A899 OF)", "2.7658", "0.0796", "10.588", "80.25", "73.3", "231.5", "2461000.5", "MBA", "N"]
SBDB_BAD = ["       (2002 AT15)", "1.8939372", "abc", "36.3813", "108.39526", "266.51127", "86.34042", "2461000.5", "APO", "Y"]


def _csv(rows, fields=SBDB_FIELDS) -> str:
    return "\n".join(",".join(f'"{v}"' for v in row) for row in [fields, *rows]) + "\n"


def test_sbdb_csv(tmp_path):
    path = tmp_path / "sbdb.csv"
    path.write_text(_csv([SBDB_EROS, SBDB_CERES, SBDB_BAD]))
    with pytest.raises(ValueError, match=rf"{path}: line 4 \(2002 AT15\): e = 'abc' is not a number"):
        read_sbdb(path)
    cat = read_sbdb(path, skip_malformed=True)
    assert (cat.format, cat.n_bodies, cat.excluded_not_nea, cat.skipped_malformed) == ("sbdb", 1, 1, 1)
    assert list(cat.rejected["location"]) == [3, 4] and "neo = 'N'" in cat.rejected["reason"][0]
    eros = cat.get("433")
    assert eros["designation"] == "433 Eros" and eros["provisional"] == "A898 PA" and eros["orbit_class"] == "AMO"
    assert eros["epoch_mjd"] == 61000.0 and eros["argp_deg"] == 178.92976 and eros["node_deg"] == 304.2701
    assert "JPL" in cat.notice
    assert read_catalogue(path, skip_malformed=True).format == "sbdb"


def test_sbdb_api_json_q_rule_and_epoch_mjd(tmp_path):
    # No neo field: the perihelion rule q = a (1 - e) < 1.3 AU decides (Ceres: q = 2.55 AU).
    fields = ["full_name", "a", "e", "i", "om", "w", "ma", "epoch_mjd", "class"]
    eros = SBDB_EROS[:7] + ["61000", "AMO"]
    ceres = SBDB_CERES[:7] + ["61000", "MBA"]
    at15 = ["       (2002 AT15)", "1.8939372", None, "36.3813", "108.39526", "266.51127", "86.34042", "61000", "APO"]
    path = tmp_path / "sbdb.json"
    path.write_text(
        json.dumps(
            {
                "signature": {"source": "NASA/JPL SBDB Query API", "version": "1.0"},
                "count": 3,
                "fields": fields,
                "data": [eros, ceres, at15],
            }
        )
    )
    with pytest.raises(ValueError, match=r"record 2 \(0-based\) \(2002 AT15\): e is missing"):
        read_sbdb(path)
    cat = read_catalogue(path, skip_malformed=True)
    assert (cat.format, cat.n_bodies, cat.excluded_not_nea, cat.skipped_malformed) == ("sbdb", 1, 1, 1)
    assert "q = a (1 - e) = 2.54564 AU >= 1.3 AU" in cat.rejected["reason"][0]
    assert cat.get("Eros")["epoch_mjd"] == 61000.0 and cat.get("Eros")["e"] == 0.222836


def test_sbdb_missing_field(tmp_path):
    path = tmp_path / "sbdb.csv"
    path.write_text(_csv([SBDB_EROS[:7]], fields=SBDB_FIELDS[:7]))
    with pytest.raises(ValueError, match=r"lacks the field\(s\) epoch \(or epoch_mjd\)"):
        read_sbdb(path)


def test_unknown_format(tmp_path):
    path = tmp_path / "notes.txt"
    path.write_text("designation,a,e\nEros,1.46,0.22\n")
    with pytest.raises(ValueError, match=rf"source = '{path}': unknown catalogue format"):
        read_catalogue(path)
    (tmp_path / "obj.json").write_text('{"a": 1}')
    with pytest.raises(ValueError, match="unknown catalogue format"):
        read_catalogue(tmp_path / "obj.json")
    with pytest.raises(ValueError, match="source = 42"):
        read_catalogue(42)


def test_missing_file(tmp_path):
    with pytest.raises(FileNotFoundError, match="nowhere.json"):
        read_catalogue(tmp_path / "nowhere.json")
    with pytest.raises(FileNotFoundError, match="nowhere.txt"):
        read_gtoc5(tmp_path / "nowhere.txt")


def test_empty_result(tmp_path):
    header_only = tmp_path / "empty.txt"
    header_only.write_text(GTOC5_HEADER)
    with pytest.raises(ValueError, match="no near-Earth asteroid left"):
        read_catalogue(header_only)
    only_distant = tmp_path / "distant.json"
    only_distant.write_text(json.dumps(_mpc_records()[2:]))
    with pytest.raises(ValueError, match=r"no near-Earth asteroid left.*1 not NEAs"):
        read_mpc(only_distant)
    (tmp_path / "none.json").write_text("[]")
    with pytest.raises(ValueError, match="no near-Earth asteroid left"):
        read_catalogue(tmp_path / "none.json")
    bad = tmp_path / "bad.txt"
    bad.write_text(GTOC5_HEADER + _gtoc5_row(e="2"))
    with pytest.raises(ValueError, match=r"no near-Earth asteroid left.*1 malformed"):
        read_gtoc5(bad, skip_malformed=True)


def test_gtoc5_detected_and_gzipped(tmp_path):
    path = tmp_path / "ast.dat"
    path.write_bytes(gzip.compress((GTOC5_HEADER + _gtoc5_row()).encode()))
    cat = read_catalogue(path)
    assert cat.format == "gtoc5" and cat.source == str(path) and cat.get("Eros")["argp_deg"] == 178.757943


# -- found in review ------------------------------------------------------------------------------
def test_four_digit_number_with_a_short_name(gtoc5, mpc):
    """gtoc5_ast_ephem.txt line 46 writes "3271 Ul" (number 3271, named Ul; MPC: Number "(3271)",
    Name "Ul", Principal_desig "1982 RB"): a number and a name, not a provisional designation, since
    provisional designations begin with a year 1800-2099."""
    assert parse_designation("3271 Ul") == Designation(3271, "Ul", None)
    for query in ("3271", "(3271)", "Ul", "3271 Ul", "3271 ul"):
        assert gtoc5.get(query)["designation"] == "3271 Ul" and mpc.get(query)["designation"] == "3271 Ul"
    assert mpc.get("1982 RB")["designation"] == "3271 Ul"


def test_name_with_a_designation_the_file_does_not_record(gtoc5):
    # GTOC5 records no provisional designation for Eros (line 5: "433 Eros"): the name decides
    assert gtoc5.get("Eros (A898 PA)")["designation"] == "433 Eros"


def test_gtoc5_header_must_be_three_lines(tmp_path):
    path = tmp_path / "one_header.txt"
    path.write_text("Epoch\ta\te\ti\tw\tNode\tM\tName\n" + _gtoc5_row() + _gtoc5_row(name="(2002 AT15)"))
    with pytest.raises(ValueError, match="lines 2 and 3 must be the header"):
        read_gtoc5(path)


def test_sbdb_comets_are_left_out(tmp_path):
    path = tmp_path / "sbdb.csv"
    comet = ["2P/Encke", "2.2", "0.85", "11.4", "334.5", "186.5", "1.0", "2461000.5", "JFc", "Y"]
    odd = ["P/2010 A2 (LINEAR)", "2.29", "0.12", "5.2", "320.0", "133.0", "2.0", "2461000.5", "MBA", "N"]
    path.write_text(_csv([SBDB_EROS, comet, odd]))
    cat = read_sbdb(path)
    assert cat.n_bodies == 1 and cat.excluded_not_nea == 2 and cat.skipped_malformed == 0
    assert all("comet" in r for r in cat.rejected["reason"])
