#!/usr/bin/env python3
"""Descriptor extraction on a Dask cluster (dask.distributed): one task per shard.

    python3 examples/python/dask_extract.py MANIFEST OUT_DIR [--shards N] [--workers W]
                                            [--scheduler tcp://host:8786] [--jobs J]

Each task runs `kintraj_gesture extract --shard I/N` (docs/formats.md, "Extracted
descriptors") on a worker, so Dask schedules, retries and spreads the shards, and kintraj does
the work; every shard writes only its own files, atomically, into OUT_DIR (which all workers
must see: a shared file system on a real cluster).  Without --scheduler a LocalCluster of
--workers processes runs here; with it, the tasks go to that cluster.  The result is the same
folder, byte for byte, as one `kintraj_gesture extract` process.  KINTRAJ_GESTURE (or
--program) names the program.  Exit 0 when every video was extracted, 1 when some failed (the
index names them), 2 on a usage or scheduling error.  The program runs with the environment
of this process for the variables Dask presets in its workers (DASK_WORKER_ENVIRON below).
"""
import argparse
import os
import subprocess
import sys


# What a Dask nanny sets in its worker processes before they start (distributed.yaml,
# distributed.nanny.pre-spawn-environ, Debian's 2022.12): tuned for numpy workers, not for the
# program a task starts.  MALLOC_TRIM_THRESHOLD_=65536 makes glibc hand freed memory back at
# once, and kintraj_gesture frees and allocates frame-sized buffers all the time: a shard of 10
# videos took 26.6 s with it against 16.6 s without (docs/performance.md).
DASK_WORKER_ENVIRON = ("MALLOC_TRIM_THRESHOLD_", "OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS")


def submitter_environ():
    """The submitting process's values of DASK_WORKER_ENVIRON (None = not set)."""
    return {k: os.environ.get(k) for k in DASK_WORKER_ENVIRON}


def program_environ(worker_environ, submitted):
    """The environment of the program a task runs: the worker's, with each variable of
    `submitted` (submitter_environ()) as the submitter had it, removed where it had none."""
    env = dict(worker_environ)
    for k, v in submitted.items():
        if v is None:
            env.pop(k, None)
        else:
            env[k] = v
    return env


def extract_shard(program, manifest, out, shard, shards, jobs, submitted):
    """Runs one shard; returns (shard, exit code, summary line, stderr).  The program runs with
    the variables of `submitted` (submitter_environ() of the submitting process, taken before
    the cluster started) as the submitter had them, not as the Dask worker has them."""
    env = program_environ(os.environ, submitted)
    r = subprocess.run([program, "extract", "--dataset", manifest, "--out", out, "--shard", f"{shard}/{shards}",
                        "--jobs", str(jobs)], capture_output=True, text=True, env=env)
    return shard, r.returncode, r.stdout.strip(), r.stderr.strip()


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("manifest")
    p.add_argument("out")
    p.add_argument("--shards", type=int, help="number of shards (default: 4 per worker)")
    p.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes (default 2)")
    p.add_argument("--scheduler", help="address of a running Dask scheduler, e.g. tcp://host:8786")
    p.add_argument("--jobs", type=int, default=1, help="videos at a time within a shard (default 1)")
    p.add_argument("--program", default=os.environ.get("KINTRAJ_GESTURE", "kintraj_gesture"))
    a = p.parse_args(argv)
    if a.workers < 1 or a.jobs < 1 or (a.shards is not None and a.shards < 1):
        p.error("--workers, --jobs and --shards must be positive")
    if not os.path.isfile(a.manifest):
        p.error(f"{a.manifest}: manifest not found")
    manifest, out = os.path.abspath(a.manifest), os.path.abspath(a.out)
    # Taken before the LocalCluster exists: its nannies set their presets in this process too.
    submitted = submitter_environ()
    from dask.distributed import Client, LocalCluster  # Debian: python3-distributed

    if a.scheduler:
        client = Client(a.scheduler)
    else:
        client = Client(LocalCluster(n_workers=a.workers, threads_per_worker=1, processes=True,
                                     dashboard_address=None))
    with client:
        workers = max(1, len(client.scheduler_info()["workers"]))
        shards = a.shards or 4 * workers
        futures = client.map(extract_shard, [a.program] * shards, [manifest] * shards, [out] * shards,
                             range(shards), [shards] * shards, [a.jobs] * shards, [submitted] * shards,
                             pure=False)
        results = client.gather(futures)
    failed = 0
    for shard, rc, summary, err in sorted(results):
        print(f"shard {shard}/{shards}: exit {rc}: {summary}")
        if rc not in (0, 1):
            print(f"dask_extract: shard {shard}/{shards} failed: {err}", file=sys.stderr)
            return 2
        failed += rc == 1
    # The last shards may have finished together: a re-run of one shard writes the index.
    if not os.path.exists(os.path.join(out, "index.csv")):
        extract_shard(a.program, manifest, out, 0, shards, a.jobs, submitted)
    if not os.path.exists(os.path.join(out, "index.csv")):
        print(f"dask_extract: {out}/index.csv was not written", file=sys.stderr)
        return 2
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
