#!/usr/bin/python3
"""Validate a folder of NDJSON road files on a Dask cluster (SPEC section 9).

    PYTHONPATH=build/dev/python /usr/bin/python3 examples/dask_validate.py ROADS/ [--out FILE]
        [--workers N | --scheduler tcp://HOST:8786]

Every `*.ndjson` / `*.geojsonl` file of the folder, sorted by name, is read with
`dask.bag.read_text` (one partition per file) and each line validated with the roadloop
Python module on the workers of a `distributed` cluster. The output is the JSON Lines of
`roadloop batch validate` over the files concatenated in that order: `{"index": i, "id": ...,
...validate's keys...}`, or `{"index": i, "id"?: ..., "error": "FILE:LINE:COL: PATH: what"}`
for a line that is not a Polygon or cannot be read, with the same keys, order and text. The
index counts across the files; FILE:LINE:COL is the place in the file itself (what
`roadloop batch validate FILE` says), not in a concatenation. Exit 0 all valid, 1 any
invalid or error, 2 no input or the run failed.

When to use which: on one machine `roadloop batch validate` is simpler and faster (a C++
stream on all cores, no scheduler, constant memory: `cat ROADS/*.ndjson | roadloop batch
validate -`). Use this when the roads do not fit one machine's time or disk, or when they
are already in a Dask workflow: the per-file function `validate_file` below maps over any
bag of lines.

Cluster: with no `--scheduler`, a LocalCluster of `--workers` processes (1 thread each) is
started and stopped, its workers given this interpreter's path to the module in PYTHONPATH.
On a real cluster the module must be importable on every worker, and the files readable at
the same path (a shared file system): copy the build's python folder (roadloop.*.so, built
for the workers' Python, with the same libraries) to each machine and start the workers with
`PYTHONPATH=/opt/roadloop/python dask worker tcp://HOST:8786`, then run this with
`--scheduler tcp://HOST:8786`. Files are UTF-8 (one that is not stops the run: exit 2); a
line is one Feature or Polygon (a line holding a FeatureCollection is an error line, as in
batch).
"""

import argparse
import collections
import glob
import itertools
import json
import os
import sys
import tempfile

PATTERNS = ("*.ndjson", "*.geojsonl")
_SPACE = " \t\r\n\x1e"  # what batch trims around a line (RFC 8142 RS included)
_COLLECTION = "a FeatureCollection is not one feature; expected a Feature or a Polygon"


def _reject_constant(name):
    raise ValueError(name)


def _strict_float(text):
    value = float(text)
    if value in (float("inf"), float("-inf")):
        raise ValueError(text)
    return value


def _unique_keys(pairs):
    value = dict(pairs)
    if len(value) != len(pairs):
        raise ValueError("duplicate key")
    return value


def _strict_json(text):
    """The value when `text` is JSON as roadloop's reader takes it (no NaN, no overflow, no
    duplicate keys), else ValueError."""
    return json.loads(text, parse_constant=_reject_constant, parse_float=_strict_float,
                      object_pairs_hook=_unique_keys)


def _read_item(text, name, line, column):
    """Reads one item as batch does: (scene dict, None), or (None, `NAME:LINE:COL: PATH: what`).

    The module's validate() has the reader's message without its place, so the item is read
    as a file by roadloop.load(), whose message has LINE:COL in the item; they are moved to
    the item's place in its file, as batch does. Only for items validate() refuses: rare.
    """
    import roadloop

    fd, path = tempfile.mkstemp(suffix=".geojson")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        try:
            return roadloop.load(path), None
        except ValueError as e:
            message = str(e)
    finally:
        os.unlink(path)
    prefix = path + ":"
    if not message.startswith(prefix):
        return None, f"{name}:{line}:{column}: {message}"
    e_line, e_column, rest = message[len(prefix):].split(":", 2)
    e_line, e_column = int(e_line), int(e_column)
    if e_line == 1:
        column += e_column - 1
    else:
        line, column = line + e_line - 1, e_column
    return None, f"{name}:{line}:{column}:{rest}"


def validate_line(text, name, line):
    """One line of `name` (1-based `line`): (verdict, the JSON line without its index).

    verdict: "valid", "invalid" or "error". The JSON text starts with "{" and has the keys
    batch writes after "index".
    """
    import roadloop

    stripped = text.lstrip(_SPACE)
    column = 1 + len(text) - len(stripped)
    stripped = stripped.rstrip(_SPACE)
    try:
        value = _strict_json(stripped)
    except ValueError:
        value = None
    out = {}
    is_feature = isinstance(value, dict) and value.get("type") == "Feature"
    if is_feature and "id" in value:
        out["id"] = value["id"]
    report = None
    if (
        isinstance(value, dict)
        and value.get("type") in ("Feature", "Polygon")
        and "format" not in value
    ):
        try:  # the fast path: the dict json.loads made
            report = roadloop.validate(value)
        except (ValueError, TypeError):
            pass
    if report is None:  # what validate() refused: read as batch reads it
        scene, error = _read_item(stripped, name, line, column)
        collection = isinstance(value, dict) and value.get("type") == "FeatureCollection"
        if scene is not None and collection:  # validate() takes a collection of one
            error = f"{name}:{line}:{column}: type: {_COLLECTION}"
        elif scene is not None:
            report = roadloop.validate(scene)
    if report is not None:
        out.update(report)
        verdict = "valid" if report["valid"] else "invalid"
    else:
        out["error"] = error
        verdict = "error"
    return verdict, json.dumps(out, separators=(",", ":"), ensure_ascii=False)


def validate_file(lines, name):
    """validate_line() over the lines of one file (a bag partition), blank lines skipped."""
    results = []
    for number, text in enumerate(lines, start=1):
        if number == 1 and text.startswith("\ufeff"):
            text = text[1:]  # a BOM is no column
        if not text.strip(_SPACE):
            continue
        results.append(validate_line(text, name, number))
    return results


def input_files(folder):
    files = set()
    for pattern in PATTERNS:
        files.update(glob.glob(os.path.join(glob.escape(folder), pattern)))
    return sorted(files, key=os.path.basename)


def run(files, client, out):
    """Validates `files` on `client`, writing JSON Lines to `out`; the exit code."""
    import dask
    import dask.bag as db

    bag = db.read_text(files, blocksize=None, encoding="utf-8")
    parts = bag.to_delayed()  # one per file, in order
    assert len(parts) == len(files)
    tasks = iter(dask.delayed(validate_file)(part, name) for part, name in zip(parts, files))
    # A window of files in flight, written in order as they end: the cluster holds the
    # results of at most `window` files, whatever the number of files.
    window = max(4, 2 * sum(client.nthreads().values()))
    pending = collections.deque(client.compute(t) for t in itertools.islice(tasks, window))
    index = 0
    bad = 0
    while pending:
        future = pending.popleft()
        results = future.result()
        future.release()
        following = next(tasks, None)
        if following is not None:
            pending.append(client.compute(following))
        for verdict, rest in results:
            out.write(f'{{"index":{index},{rest[1:]}\n')
            index += 1
            bad += verdict != "valid"
    out.flush()
    return 1 if bad else 0


def main(argv=None):
    parser = argparse.ArgumentParser(
        description="Validate a folder of NDJSON roads on Dask; prints what `roadloop batch "
        "validate` prints for the files concatenated in name order."
    )
    parser.add_argument("folder", help="folder of *.ndjson / *.geojsonl files")
    parser.add_argument("--scheduler", help="address of a running scheduler, tcp://HOST:8786")
    parser.add_argument("--workers", type=int, default=2,
                        help="LocalCluster worker processes when there is no --scheduler")
    parser.add_argument("--out", help="output file (default: stdout)")
    parser.add_argument("--local-directory", help="LocalCluster scratch folder (default: a "
                        "temporary folder, removed at the end)")
    args = parser.parse_args(argv)
    if args.workers < 1:
        parser.error("--workers must be >= 1")

    if not os.path.isdir(args.folder):
        print(f"dask_validate: {args.folder}: not a folder", file=sys.stderr)
        return 2
    files = input_files(args.folder)
    if not files:
        print(f"dask_validate: {args.folder}: no *.ndjson or *.geojsonl files", file=sys.stderr)
        return 2

    try:  # here too: fail early, and find the folder the workers need
        import roadloop
        from distributed import Client, LocalCluster
    except ImportError as e:
        print(f"dask_validate: {e} (PYTHONPATH must name the folder of roadloop.*.so; Dask "
              "is Debian's python3-dask and python3-distributed, for /usr/bin/python3)",
              file=sys.stderr)
        return 2

    out = open(args.out, "w", encoding="utf-8") if args.out else sys.stdout
    try:
        if args.scheduler:
            with Client(args.scheduler) as client:
                return run(files, client, out)
        module_dir = os.path.dirname(os.path.abspath(roadloop.__file__))
        path = os.pathsep.join(p for p in (module_dir, os.environ.get("PYTHONPATH")) if p)
        with tempfile.TemporaryDirectory(prefix="dask-validate-") as scratch:
            with LocalCluster(
                n_workers=args.workers,
                threads_per_worker=1,
                processes=True,
                dashboard_address=None,
                local_directory=args.local_directory or scratch,
                env={"PYTHONPATH": path},
            ) as cluster, Client(cluster) as client:
                return run(files, client, out)
    except Exception as e:  # a file that cannot be read, a lost cluster
        print(f"dask_validate: {type(e).__name__}: {e}", file=sys.stderr)
        return 2
    finally:
        if out is not sys.stdout:
            out.close()


if __name__ == "__main__":
    sys.exit(main())
