"""Fault injection for tests/faults, in every Python process started with this folder on
PYTHONPATH (Snakemake and its jobs).  Does nothing unless a FAULT_* variable is set.

FAULT_HOLD_RENAME=<name>  the atomic rename onto a file called <name> blocks forever, so the
                          test can kill -9 the job at the worst moment (temporary file written,
                          target not yet in place).
FAULT_ENOSPC=<name>       writing a dataset into the temporary file of <name> fails with
                          ENOSPC, as on a full disk.
"""

import os

HOLD = os.environ.get("FAULT_HOLD_RENAME")
ENOSPC = os.environ.get("FAULT_ENOSPC")

if HOLD:
    import time

    _replace = os.replace

    def _held_replace(src, dst, *args, **kwargs):
        if os.path.basename(os.fspath(dst)) == HOLD:
            while True:
                time.sleep(1)
        return _replace(src, dst, *args, **kwargs)

    os.replace = _held_replace

if ENOSPC:
    import errno

    import h5py

    _create_dataset = h5py.Group.create_dataset

    def _full_disk(self, name, *args, **kwargs):
        if os.path.basename(self.file.filename).startswith(f".{ENOSPC}."):
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), self.file.filename)
        return _create_dataset(self, name, *args, **kwargs)

    h5py.Group.create_dataset = _full_disk
