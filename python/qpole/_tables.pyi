# Type stubs of qpole._tables (python/qpole/_tables.py).
import os
from typing import Any

def have_pandas() -> bool: ...

# pandas.DataFrame when pandas is importable and as_frame is not False, else
# a numpy structured array.
def read_csv(path: str | os.PathLike[str], as_frame: bool | None = ...) -> Any: ...
