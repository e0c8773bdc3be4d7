"""modrob: modular reconfigurable robots (Chen 1994) and grasp planning from Python.

Thin bindings over the modrob crates: every call runs the Rust library function the
`modrob` CLI runs, with the same numbers and the same error messages. Links, ports
and fingers are numbered from 1, as in the thesis and the CLI; joint values follow
the AIM's columns. Long calls (counting, enumeration, optimisation, batch FK, IK)
release the GIL.
"""

from os import PathLike
from typing import Any, Iterator, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str

ArrayLike = npt.ArrayLike
StrPath = Union[str, PathLike[str]]

class ModrobError(Exception):
    """Every error modrob raises: bad input (named by file, line, field and value) or
    a result that is not one."""

class GroupsError(ModrobError):
    """modrob-groups: permutation groups, cycle indices, Pólya counts (thesis Ch. 3)."""

class AimError(ModrobError):
    """modrob-aim: catalogs, module databases, AIMs, patterns, RobotEnumerate (Ch. 2-4)."""

class KinematicsError(ModrobError):
    """modrob-kinematics: models, FK, Jacobians, IK, URDF (thesis Ch. 5)."""

class TaskError(ModrobError):
    """modrob-task: task files, the ACEF and the searches (thesis Ch. 6)."""

class GraspError(ModrobError):
    """modrob-grasp: planar and 3-D force closure (Ch. 7; Zheng & Qian 2005)."""

class Catalog:
    """A module catalog: link types (ports, symmetry) and joint types (thesis 2.3),
    or a CoBRA/Timor module database."""

    @staticmethod
    def thesis() -> Catalog:
        """The thesis' modules (Ch. 2.3): links L (prism), B (cube), FB (fixed base);
        joints R, P, H, C, Rl."""
    @staticmethod
    def from_file(path: StrPath) -> Catalog:
        """A TOML catalog or a CoBRA/Timor module database (JSON), by extension or
        first character, as `--catalog` is read."""
    @staticmethod
    def from_toml(text: str, name: str = "<string>") -> Catalog:
        """A TOML catalog from its text; `name` names it in errors."""
    @property
    def is_module_db(self) -> bool: ...
    @property
    def links(self) -> list[str]:
        """Link type names (a module database: module IDs)."""
    @property
    def joints(self) -> list[str]:
        """Joint type names (empty for a module database)."""
    @property
    def warnings(self) -> list[str]:
        """A module database's warnings (unknown fields)."""
    def to_text(self) -> str:
        """The catalog as TOML (a module database: CoBRA JSON)."""
    def link(self, name: str) -> Link:
        """The link type (or module) called `name`."""

class Link:
    """A link type (or module) with the rotation group derived from its ports (3.2)."""

    name: str
    ports: int
    def rotation_group(self) -> RotationGroup:
        """Every proper rotation mapping the port set onto itself, on the ports (3.2)."""

class RotationGroup:
    """A link's rotation group as a permutation group on its ports (3.2)."""

    @property
    def order(self) -> int: ...
    @property
    def elements(self) -> list[list[int]]:
        """1-based port images, sorted."""
    @property
    def cycle_index(self) -> list[tuple[int, list[int]]]:
        """(count, cycle_type) terms of the cycle index (Def. 3.11, eq. 3.9)."""
    def __len__(self) -> int: ...

def patterns(
    link: str = "L",
    joints: Sequence[str] = ("R", "H"),
    *,
    labelled: bool = False,
    keyed_p: bool = False,
    list: bool = False,
    catalog: Optional[Catalog] = None,
) -> dict[str, Any]:
    """Distinct joint assembly patterns on a link (4.1), as `modrob patterns --json`:
    Pólya (Thm. 3.12), or Burnside over keyed orientations (4.1.3)."""

class Aim:
    """An assembly incidence matrix (Defs. 4.4, 4.5) in the thesis' text form."""

    @staticmethod
    def parse(text: str) -> Aim: ...
    @classmethod
    def from_file(cls, path: StrPath) -> Aim: ...
    @property
    def links(self) -> list[str]: ...
    @property
    def joints(self) -> list[str]: ...
    @property
    def matrix(self) -> list[list[int]]:
        """1-based ports, 0 where a joint is not on a link."""
    @property
    def ev_list(self) -> list[list[tuple[int, int]]]:
        """The EV-list (Def. 5.7), 1-based."""
    def validate(self, catalog: Optional[Catalog] = None) -> None: ...
    def hashed(
        self,
        link_types: Optional[Sequence[str]] = None,
        joint_types: Optional[Sequence[str]] = None,
        catalog: Optional[Catalog] = None,
    ) -> list[list[int]]:
        """The hashed AIM (Def. 4.15, eq. 4.9)."""
    def canonical(self, catalog: Optional[Catalog] = None) -> Aim:
        """The canonical form (Defs. 4.10, 4.12)."""
    def equivalent(self, other: Aim, catalog: Optional[Catalog] = None) -> bool:
        """Equivalence up to relabelling and link symmetry (Defs. 4.10, 4.12)."""
    def __eq__(self, other: object) -> bool: ...
    def __hash__(self) -> int: ...

class AimIterator(Iterator[Aim]):
    def __iter__(self) -> AimIterator: ...
    def __next__(self) -> Aim: ...

def count(
    *,
    links: Sequence[str],
    joints: Sequence[str],
    base: Optional[str] = None,
    base_port: Optional[int] = None,
    topology: str = "all",
    rules: Sequence[str] = (),
    keyed_p: bool = False,
    catalog: Optional[Catalog] = None,
) -> int:
    """Distinct configurations (RobotEnumerate, 4.3), as `modrob enumerate --count`."""

def counts(
    *,
    links: Sequence[str],
    joints: Sequence[str],
    base: Optional[str] = None,
    base_port: Optional[int] = None,
    topology: str = "all",
    rules: Sequence[str] = (),
    keyed_p: bool = False,
    catalog: Optional[Catalog] = None,
) -> dict[str, Any]:
    """`{distinct, brute_force, by_topology}` as `modrob enumerate --count --json`."""

def enumerate(
    *,
    links: Sequence[str],
    joints: Sequence[str],
    base: Optional[str] = None,
    base_port: Optional[int] = None,
    topology: str = "all",
    rules: Sequence[str] = (),
    keyed_p: bool = False,
    catalog: Optional[Catalog] = None,
) -> AimIterator:
    """Every distinct configuration (RobotEnumerate, 4.3), lazily, in CLI order."""

class IkResult:
    angles: npt.NDArray[np.float64]
    converged: bool
    residual: float
    iterations: int
    starts: int

class Model:
    """The kinematic model of an AIM (5.1.3); the base link's frame is the world frame."""

    def __init__(self, aim: Union[Aim, str], catalog: Optional[Catalog] = None, base: int = 1) -> None: ...
    @property
    def dof(self) -> int: ...
    @property
    def link_count(self) -> int: ...
    @property
    def link_types(self) -> list[str]: ...
    @property
    def end_links(self) -> list[int]: ...
    @property
    def variable_ranges(self) -> list[tuple[float, float]]: ...
    def fk(self, q: ArrayLike, link: Optional[int] = None) -> npt.NDArray[np.float64]:
        """(links, 4, 4) poses in the base frame, or link `link`'s (4, 4) (5.1.3)."""
    def fk_many(
        self,
        q: ArrayLike,
        link: Optional[int] = None,
        out: Optional[npt.NDArray[np.float64]] = None,
    ) -> npt.NDArray[np.float64]:
        """FK of every row of an (N, dof) array: (N, links, 4, 4) or (N, 4, 4); with
        out, written into that writeable C-contiguous float64 array of the answer's
        shape (KinematicsError otherwise), which is returned."""
    def jacobian(self, q: ArrayLike, kind: str = "spatial", link: Optional[int] = None) -> npt.NDArray[np.float64]:
        """spatial (5.26), body (5.62), end (J^e, 5.71; 3 x dof) or end6 (J^E, 5.69)."""
    def ik(
        self,
        target: ArrayLike,
        seed: int = 0,
        link: Optional[int] = None,
        q0: Optional[ArrayLike] = None,
    ) -> IkResult:
        """The NIK of 5.3 for a position (3,) or a pose (4, 4)."""
    def to_urdf(self, name: str = "robot") -> str: ...
    def to_mjcf(self, name: str = "robot") -> str: ...

class Assembly:
    """A CoBRA/Timor assembly read against a module database."""

    @staticmethod
    def from_file(path: StrPath, catalog: Catalog) -> Assembly: ...
    @property
    def modules(self) -> list[str]: ...
    def to_json(self) -> str: ...
    def to_aim(self) -> Aim: ...
    def model(self) -> AssemblyModel: ...

class AssemblyModel:
    """Kinematics of an assembly: joints in moduleOrder, then file order."""

    @property
    def dof(self) -> int: ...
    @property
    def body_names(self) -> list[tuple[int, str]]: ...
    def fk(self, q: Optional[ArrayLike] = None) -> npt.NDArray[np.float64]: ...
    def tcp(self, q: Optional[ArrayLike] = None) -> npt.NDArray[np.float64]: ...
    def jacobian(self, q: Optional[ArrayLike] = None) -> npt.NDArray[np.float64]: ...
    def ik(self, target: ArrayLike, seed: int = 0) -> IkResult: ...
    def to_urdf(self, name: Optional[str] = None) -> str: ...

class OptimizeResult:
    """The answer of `optimize`, with the fields of `modrob optimize --json`."""

    @property
    def best(self) -> Optional[Aim]: ...
    @property
    def fitness(self) -> float:
        """Ψ = Φ·μ (Def. 6.5)."""
    @property
    def evaluations(self) -> int: ...
    @property
    def search(self) -> str: ...
    @property
    def space(self) -> int: ...
    @property
    def undecided_evaluations(self) -> int: ...
    def to_dict(self) -> dict[str, Any]: ...

def optimize(
    task: Union[StrPath, dict[str, Any], None] = None,
    *,
    search: Optional[str] = None,
    seed: Optional[int] = None,
    catalog: Optional[Catalog] = None,
) -> OptimizeResult:
    """A task-optimal configuration (Ch. 6): exhaustive, ga, sa or nsga2 over the ACEF."""

def force_closure_3d(
    contacts: ArrayLike,
    normals: ArrayLike,
    mu: float,
    *,
    sides: int = 4,
    gamma: Optional[float] = None,
    exact: bool = False,
    wrenches: Optional[str] = None,
) -> dict[str, Any]:
    """3-D frictional force closure by ray shooting (Zheng & Qian 2005, Thm. 2)."""

def force_closure_3d_file(path: StrPath, *, exact: bool = False, wrenches: Optional[str] = None) -> dict[str, Any]:
    """The 3-D test of a grasp file, as `modrob grasp fc3d --input FILE --json`."""

def force_closure_planar(object: str, contacts: Sequence[float], mu: float) -> dict[str, Any]:
    """ForceClosure (7.29-7.31) and FCGRASPID (7.4.3.2), as `modrob grasp planar --json`."""

def two_finger(object: str, u1: float, u2: float, mu: float) -> str:
    """The two-finger test (Def. 7.3, 7.6-7.9): squeezing, expanding or not_force_closure."""
