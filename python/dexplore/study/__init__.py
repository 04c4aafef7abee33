"""Seed-matched experiment sweeps: a grid of episode configs, run resumably on a process pool or Dask.

Modules, each depending only on the ones above it:

- ``store``: the sweep directory (trial directories published by rename, the lock);
- ``results``: what a sweep directory holds for its readers (trials, results.csv);
  ``dexplore.report`` needs nothing else;
- ``spec``: sweep files, their expansion into trials, trial ids;
- ``runner``: running the unfinished trials on a process pool or a Dask cluster.

This package imports none of them, so reading results does not load the runner.
"""
