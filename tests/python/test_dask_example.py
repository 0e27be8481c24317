"""examples/dask_validate.py (SPEC section 9) on a LocalCluster of two worker processes equals
`roadloop batch validate` line for line.

Three NDJSON files, ~200 features: valid and invalid polygons (holes, bow ties), string,
numeric and object ids, MultiPolygons and LineStrings, broken lines, NaN and overflowing
numbers, a FeatureCollection line, blank lines, leading blanks, a BOM and an RFC 8142 RS.

Compared: (1) the example's output with `roadloop batch validate` on the concatenation of the
files: the same lines, parsed and as text, except the place in error lines (FILE:LINE:COL),
which the example gives in each file; (2) its output, as text, with batch run on each file in
turn, the index counted on across files: equal to the byte, error places included.
"""

import json
import math
import os
import pathlib
import random
import re
import signal
import subprocess
import sys

import pytest

from conftest import SOURCE_DIR

EXAMPLE = SOURCE_DIR / "examples" / "dask_validate.py"
TIMEOUT = 300  # seconds for one run of the example; the cluster starts in a few


def polygon(rng, n, holes=False):
    cx, cy = rng.uniform(-1e4, 1e4), rng.uniform(-1e4, 1e4)
    radius = rng.uniform(1.0, 500.0)
    angles = sorted(rng.uniform(0, 2 * math.pi) for _ in range(n))
    radii = [radius * rng.uniform(0.6, 1.0) for _ in angles]  # star-shaped: simple
    loop = [[cx + r * math.cos(a), cy + r * math.sin(a)] for r, a in zip(radii, angles)]
    if rng.random() < 0.5:
        loop.reverse()
    rings = [loop + [loop[0]]]
    if holes:
        r = radius * 0.2
        hole = [[cx + r * math.cos(a), cy + r * math.sin(a)] for a in (0, 2, 4)]
        rings.append(hole + [hole[0]])
    return {"type": "Polygon", "coordinates": rings}


def bow_tie(rng):
    x, y, s = rng.uniform(-100, 100), rng.uniform(-100, 100), rng.uniform(1, 10)
    loop = [[x, y], [x + s, y], [x, y + s], [x + s, y + s], [x, y]]
    return {"type": "Polygon", "coordinates": [loop]}


def feature(geometry, fid=None):
    f = {"type": "Feature"}
    if fid is not None:
        f["id"] = fid
    f["properties"] = {"name": "road"}
    f["geometry"] = geometry
    return f


def line_of(value):
    return json.dumps(value, allow_nan=True)


def make_lines(rng, count, file_no):
    lines = []
    for i in range(count):
        fid = rng.choice([None, i + 1000 * file_no, f"road-{file_no}-{i}", -i, 1.5 * i])
        kind = rng.random()
        if kind < 0.55:
            g = polygon(rng, rng.randint(3, 60), holes=rng.random() < 0.2)
            lines.append(line_of(feature(g, fid)))
        elif kind < 0.7:
            lines.append(line_of(feature(bow_tie(rng), fid)))
        elif kind < 0.75:
            lines.append(line_of(polygon(rng, rng.randint(3, 20))))  # a bare geometry
        elif kind < 0.8:
            mp = {"type": "MultiPolygon", "coordinates": [polygon(rng, 5)["coordinates"]]}
            lines.append(line_of(feature(mp, fid)))
        elif kind < 0.84:
            ls = {"type": "LineString", "coordinates": [[0, 0], [1, 1]]}
            lines.append(line_of(feature(ls, fid)))
        elif kind < 0.88:
            text = line_of(feature(polygon(rng, 8), fid))
            lines.append(text[: rng.randint(5, len(text) - 5)])  # a broken line
        elif kind < 0.91:
            g = polygon(rng, 6)
            g["coordinates"][0][2][0] = float("nan")
            lines.append(line_of(feature(g, fid)))
        elif kind < 0.93:
            text = line_of(feature(polygon(rng, 6), fid))
            lines.append(text.replace("[[[", "[[[1e400, 0], [", 1))  # overflows a double
        elif kind < 0.95:
            lines.append("   \t" + line_of(feature({"type": "Point", "coordinates": [1, 2]}, fid)))
        elif kind < 0.97:
            lines.append(line_of(feature(None, fid)))  # no geometry
        else:
            lines.append(line_of(feature(polygon(rng, 4), {"n": i, "tag": "é"})))
        if rng.random() < 0.05:
            lines.append("")  # blank lines are no feature
    return lines


@pytest.fixture
def roads(tmp_path):
    """A folder of three NDJSON files (and a file the example must not read)."""
    rng = random.Random(11)
    folder = tmp_path / "roads"
    folder.mkdir()
    names = ["a_city.ndjson", "b_town.geojsonl", "c_village.ndjson"]
    for no, (name, count) in enumerate(zip(names, (80, 70, 50))):
        lines = make_lines(rng, count, no)
        if no == 1:
            collection = {"type": "FeatureCollection", "features": [feature(polygon(rng, 5), 1)]}
            lines.insert(10, line_of(collection))  # an error line (not first: not the layout)
            lines.insert(20, "\x1e" + line_of(feature(polygon(rng, 7), "rs")))
            lines.insert(30, "[1, 2]")
        (folder / name).write_text("\n".join(lines) + "\n", encoding="utf-8")
    (folder / "notes.txt").write_text("not roads\n")
    return folder, [folder / n for n in names]


def run(args, cwd, env=None):
    """Runs a process in its own session; on a timeout the whole group (the cluster's worker
    processes too) is killed."""
    p = subprocess.Popen([str(a) for a in args], cwd=cwd, env=env, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, encoding="utf-8",
                         start_new_session=True)
    try:
        out, err = p.communicate(timeout=TIMEOUT)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        out, err = p.communicate()
        pytest.fail(f"{args[:2]} did not end in {TIMEOUT} s:\n{err[-4000:]}")
    return p.returncode, out, err


def split_place(error):
    """`FILE:LINE:COL: rest` -> (FILE, LINE, COL, rest)."""
    head, rest = error.split(": ", 1)
    name, line, column = head.rsplit(":", 2)
    return name, int(line), int(column), rest


def renumber(text, index):
    prefix = '{"index":'
    assert text.startswith(prefix), text
    comma = text.index(",")
    return f"{prefix}{index}{text[comma:]}"


NUMBER = re.compile(r"-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?")


def same_text(mine, theirs):
    """The two lines are the same text but perhaps for the digits of a number that reads as the
    same double: Python writes the shortest digits, nlohmann's Grisu2 now and then one more."""
    if mine == theirs:
        return True
    if NUMBER.split(mine) != NUMBER.split(theirs):
        return False
    pairs = zip(NUMBER.findall(mine), NUMBER.findall(theirs))
    return all(a == b or float(a) == float(b) for a, b in pairs)


@pytest.mark.slow
def test_dask_example_equals_batch(cli, roads, tmp_path):
    folder, files = roads
    cwd = tmp_path / "cwd"  # anything Dask writes where it runs lands here, not in the repo
    cwd.mkdir()

    concatenation = tmp_path / "all.ndjson"
    concatenation.write_text("".join(f.read_text(encoding="utf-8") for f in files),
                             encoding="utf-8")
    r = cli.run("batch", "validate", concatenation, "--jobs", "2")
    assert r.returncode == 1, r.stderr
    batch = r.stdout.splitlines()
    assert 180 <= len(batch) <= 230, len(batch)

    # batch on each file, as the example names it (folder/name), the index counted on
    per_file = []
    for f in files:
        r = cli.run("batch", "validate", folder / f.name)
        assert r.returncode == 1, r.stderr
        per_file += [renumber(t, len(per_file) + k) for k, t in enumerate(r.stdout.splitlines())]

    out = tmp_path / "dask.jsonl"
    code, stdout, stderr = run(
        [sys.executable, EXAMPLE, folder, "--workers", "2", "--out", out,
         "--local-directory", tmp_path / "dask-scratch"], cwd=cwd)
    assert code == 1, stderr
    assert stdout == ""
    example = out.read_text(encoding="utf-8").splitlines()
    assert not list(cwd.iterdir()), list(cwd.iterdir())

    # (1) the concatenation: the same lines but for the place of errors
    assert len(example) == len(batch)
    kinds = {"valid": 0, "invalid": 0, "error": 0, "id": 0}
    exact = 0
    for k, (mine, theirs) in enumerate(zip(example, batch)):
        a, b = json.loads(mine), json.loads(theirs)
        assert list(a) == list(b), (k, mine, theirs)
        if "error" in b:
            kinds["error"] += 1
            name_a, line_a, col_a, rest_a = split_place(a.pop("error"))
            name_b, line_b, col_b, rest_b = split_place(b.pop("error"))
            assert name_b == str(concatenation)
            assert pathlib.Path(name_a).parent == folder, name_a
            assert rest_a == rest_b, (k, mine, theirs)
            assert col_a == col_b, (k, mine, theirs)
            assert a == b, (k, mine, theirs)
        else:
            kinds["valid" if b["valid"] else "invalid"] += 1
            assert a == b, (k, mine, theirs)
            assert same_text(mine, theirs), (k, mine, theirs)  # the text too
            exact += mine == theirs
        kinds["id"] += "id" in b
    assert kinds["valid"] > 50 and kinds["invalid"] > 10 and kinds["error"] > 20, kinds
    assert kinds["id"] > 100, kinds
    assert exact > (kinds["valid"] + kinds["invalid"]) // 2, exact  # most are to the byte

    # (2) batch file by file: the same text, error places included
    assert len(example) == len(per_file)
    for k, (mine, theirs) in enumerate(zip(example, per_file)):
        assert same_text(mine, theirs), (k, mine, theirs)
        assert json.loads(mine) == json.loads(theirs), (k, mine, theirs)

    # to stdout, and an exit code of 0 when all are valid (star-shaped loops: simple)
    good = tmp_path / "good"
    good.mkdir()
    rng = random.Random(5)
    lines = [line_of(feature(polygon(rng, 12), k)) for k in range(5)]
    (good / "x.ndjson").write_text("\n".join(lines) + "\n")
    code, stdout, stderr = run([sys.executable, EXAMPLE, good, "--workers", "1",
                                "--local-directory", tmp_path / "dask-scratch"], cwd=cwd)
    r = cli.run("batch", "validate", good / "x.ndjson")
    assert r.returncode == 0, r.stdout
    assert code == 0, stderr
    assert all(map(same_text, stdout.splitlines(), r.stdout.splitlines())), (stdout, r.stdout)
    assert len(stdout.splitlines()) == len(lines) == len(r.stdout.splitlines())
    assert not list(cwd.iterdir())


def test_dask_example_refuses_a_folder_without_roads(tmp_path):
    code, _, stderr = run([sys.executable, EXAMPLE, tmp_path], cwd=tmp_path)
    assert code == 2 and "no *.ndjson" in stderr, stderr
