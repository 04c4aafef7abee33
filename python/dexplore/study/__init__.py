"""Seed-matched experiment sweeps: a grid of episode configs, run resumably on a process pool or Dask.

Modules, each depending only on the ones above it:

- ``spec``: sweep files, their expansion into trials, trial ids;
- ``identity``: what a finished trial must still match to be reused (code id,
  effective config, map file contents), and why it is redone otherwise;
- ``runner``: running the unfinished (or stale) trials on a process pool or a Dask cluster.

The sweep directory itself is below this package, where dexplore.report reads it
too: ``dexplore.sweep_dir`` (trial directories published by rename, the lock) and
``dexplore.sweep_results`` (what the directory holds for its readers: trials,
results.csv). This package imports none of its modules, so importing it loads no
runner.
"""
