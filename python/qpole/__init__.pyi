# Type stubs of the qpole package (python/qpole/__init__.py); py.typed marks
# the package as typed (PEP 561).
from . import vector as vector
from ._data import configs_dir as configs_dir
from ._qpole import Error as Error, NumericalError as NumericalError
from ._tables import read_csv as read_csv
from .env import ENV_DEFAULTS as ENV_DEFAULTS, CartPole as CartPole
from .runs import Policy as Policy, Run as Run, load as load, train as train
from .studies import (
    Study as Study,
    aggregate as aggregate,
    load_study as load_study,
    reproduce as reproduce,
    sweep as sweep,
    tune as tune,
)

# step() before reset() (defined in qpole._compat). With gymnasium importable
# it is also a gymnasium.error.ResetNeeded, which a stub cannot name (gymnasium
# is optional).
class ResetNeeded(RuntimeError): ...

HAVE_GYMNASIUM: bool
__version__: str
__all__ = [
    "CartPole", "ENV_DEFAULTS", "Error", "HAVE_GYMNASIUM", "NumericalError", "Policy", "ResetNeeded", "Run",
    "Study", "aggregate", "configs_dir", "load", "load_study", "read_csv", "reproduce", "sweep", "train", "tune",
    "vector",
]
