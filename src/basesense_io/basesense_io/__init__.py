"""Reading basesense's inputs and writing its outputs, one layer per kind of file.

Every command and node reads its files through here, so every one gets the same checks and the
same kind of error: :class:`InputError` (the file, the place in it, what was expected), which the
command line prints as one line with a non-zero exit.

- :mod:`basesense_io.text`: bytes to text (UTF-8, a byte-order mark dropped, binary files refused);
- :mod:`basesense_io.table`: CSV tables (header, duplicate columns, numbers with line and column);
- :mod:`basesense_io.samples`: the samples CSV convention of ``estimate`` and ``identify``;
- :mod:`basesense_io.yamldoc`: YAML documents (syntax errors with line and column, keys);
- :mod:`basesense_io.urdf`: URDF files (well-formed XML, a ``<robot>`` root);
- :mod:`basesense_io.bag`: rosbag2 bags (opening, messages, an unfinished MCAP pointed to reindex);
- :mod:`basesense_io.reindex`: recovering an MCAP bag whose recording was killed;
- :mod:`basesense_io.outputs`: outputs never the input, written to a temporary file and renamed.
"""
from basesense_io.errors import InputError

__all__ = ["InputError"]
