"""Physical parameter set of the virtual test bench, stored as data (PyBaMM style).

Every parameter carries its unit in its name and, in the YAML file, a ``unit``, a
``description`` and a ``citation`` (a literature source, or "calibrated" with the
calibration that produced it). The calibrated set shipped with the package is
``dmfcflow/bench/calibrated.yaml``; :func:`load_bench_parameters` reads it (or any file of
the same shape).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field, fields
from importlib import resources
from pathlib import Path

import yaml

from dmfcflow.data.readers import load_yaml
from dmfcflow.errors import DmfcflowError
from dmfcflow.model.parameters import read_parameter_document
from dmfcflow.model.quantities import unit

#: Reference temperature of every Arrhenius law of the bench (K).
T_REF_K = 323.15


class BenchParameterError(DmfcflowError):
    """A bench parameter file that cannot be used (the message names file and key)."""


@dataclass(frozen=True)
class BenchParameters:
    """Physical parameters of the virtual DMFC bench (units in every name).

    Arrhenius laws are written ``q(T) = q_ref * exp(E_K * (1/T_ref - 1/T))`` with
    ``T_ref = 323.15 K`` and ``E_K = E_a / R`` the activation temperature in K.
    """

    # geometry (paper Sec. 2.1: 30.94 x 30.65 mm2 active area, 415.06 mm serpentine, 12 U-turns)
    active_area_cm2: float = 9.483
    channel_length_cm: float = 41.506
    n_segments: int = 26
    # thermodynamics
    E_rev_298_V: float = 1.21
    dE_rev_dT_V_K: float = -1.4e-4
    # anode transport: channel-side (Leveque) and diffusion-layer mass-transfer coefficients
    k_channel_ref_cm_s: float = 1.0e-3
    F_M_ref_ccm: float = 4.5
    channel_flow_exponent: float = 1.0 / 3.0
    k_diffusion_layer_ref_cm_s: float = 1.0e-3
    E_diffusion_K: float = 2436.0
    # membrane: methanol diffusion and electro-osmotic drag
    membrane_thickness_cm: float = 0.0178
    D_membrane_ref_cm2_s: float = 3.9e-6
    E_membrane_K: float = 2436.0
    drag_water_ref: float = 2.64
    E_drag_K: float = 1029.0
    c_water_mol_L: float = 55.5
    # anode kinetics (methanol oxidation on Pt-Ru)
    j0_anode_ref_A_cm2: float = 1.0e-3
    alpha_anode: float = 0.5
    order_anode: float = 0.5
    E_anode_K: float = 4280.0
    c_ref_mol_L: float = 1.0
    # cathode kinetics (oxygen reduction on Pt, carrying the crossover current)
    j0_cathode_ref_A_cm2: float = 1.0e-4
    alpha_cathode: float = 0.5
    E_cathode_K: float = 8800.0
    x_O2_air: float = 0.2095
    h_O2_mol_s_cm2: float = 2.0e-5
    F_A_ref_sccm: float = 110.0
    h_O2_flow_exponent: float = 0.5
    # ohmic: area-specific resistance (membrane + contacts)
    asr_ref_ohm_cm2: float = 1.13
    E_asr_K: float = 916.91
    # ageing: voltage loss per operating hour (uniform over current density)
    degradation_rate_V_h: float = 3.0e-4
    # metadata (not physics)
    name: str = field(default="unnamed", compare=False)
    citation: str = field(default="", compare=False)
    units: dict = field(default_factory=dict, compare=False, repr=False)
    descriptions: dict = field(default_factory=dict, compare=False, repr=False)
    citations: dict = field(default_factory=dict, compare=False, repr=False)
    provenance: dict = field(default_factory=dict, compare=False, repr=False)

    def __post_init__(self):
        for f in physical_fields():
            value = getattr(self, f)
            if f == "n_segments":
                if int(value) != value or value < 1:
                    raise BenchParameterError(f"n_segments must be a positive integer, got {value}")
                object.__setattr__(self, f, int(value))
                continue
            value = float(value)
            if value != value or value in (float("inf"), float("-inf")):
                raise BenchParameterError(f"bench parameter {f} must be finite, got {value}")
            if f not in ("dE_rev_dT_V_K",) and value < 0:
                raise BenchParameterError(f"bench parameter {f} must be >= 0, got {value}")
            object.__setattr__(self, f, value)

    def replace(self, **values) -> BenchParameters:
        """A copy with some values changed, e.g. ``p.replace(alpha_cathode=0.4)``."""
        unknown = set(values) - set(physical_fields()) - {"name", "citation", "provenance"}
        if unknown:
            raise KeyError(f"unknown bench parameter(s) {sorted(unknown)}")
        return dataclasses.replace(self, **values)

    def as_dict(self) -> dict[str, float]:
        """``{name: value}`` of every physical parameter."""
        return {f: getattr(self, f) for f in physical_fields()}


_META = {"name", "citation", "units", "descriptions", "citations", "provenance"}


def physical_fields() -> tuple[str, ...]:
    """Names of the physical parameters of :class:`BenchParameters`, in order."""
    return tuple(f.name for f in fields(BenchParameters) if f.name not in _META)


def parameters_from_document(doc: dict, source: str = "<document>") -> BenchParameters:
    """Build a parameter set from the parsed YAML document of a bench parameter file
    (the shape of :func:`dmfcflow.model.parameters.read_parameter_document`)."""
    known = physical_fields()
    d = read_parameter_document(doc, source, known, "bench parameter file", BenchParameterError)
    missing = set(known) - set(d.values)
    if missing:
        raise BenchParameterError(f"{source}: missing bench parameter(s) {sorted(missing)}")
    try:
        return BenchParameters(
            **d.values,
            name=d.name,
            citation=d.citation,
            units=d.units,
            descriptions=d.descriptions,
            citations=d.citations,
            provenance=d.provenance,
        )
    except (TypeError, ValueError) as err:
        raise BenchParameterError(f"{source}: {err}") from None


def load_bench_parameters(path: str | Path | None = None) -> BenchParameters:
    """The calibrated bench parameter set shipped in the package, or one from ``path``."""
    if path is None:
        text = (resources.files("dmfcflow") / "bench" / "calibrated.yaml").read_text()
        source = "dmfcflow/bench/calibrated.yaml"
        return parameters_from_document(load_yaml(source, text), source)
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"bench parameter file {path} does not exist")
    return parameters_from_document(load_yaml(path), str(path))


_SCOTT = (
    "K. Scott, W. Taama, P. Argyropoulos, J. Power Sources 79 (1999) 43-59 "
    "(methanol diffusivity, 2436 K activation temperature)"
)
_GARCIA = (
    "B. L. Garcia, V. A. Sethuraman, J. W. Weidner, R. E. White, R. Dougal, "
    "J. Fuel Cell Sci. Technol. 1 (2004) 43-48"
)
_PAPER = (
    "Yang et al., Adaptive operation strategy for voltage stability enhancement in active DMFCs"
)
CALIBRATED = "calibrated (dmfcflow.bench.calibration, see provenance)"

#: name -> (unit, description, citation) of every physical parameter.
PARAMETER_INFO: dict[str, tuple[str, str, str]] = {
    "active_area_cm2": (
        unit("active_area_cm2"),
        "active area, 30.94 x 30.65 mm2",
        _PAPER + ", Sec. 2.1",
    ),
    "channel_length_cm": ("cm", "serpentine channel length (12 U-turns)", _PAPER + ", Sec. 2.1"),
    "n_segments": ("1", "segments of the along-channel discretisation", "model choice"),
    "E_rev_298_V": ("V", "reversible cell voltage at 298.15 K", _PAPER + " (V_th = 1.21 V)"),
    "dE_rev_dT_V_K": (
        "V/K",
        "dE_rev/dT = dS/(6F), liquid methanol + O2 -> CO2 + liquid water",
        "NIST-JANAF thermochemical tables (dS = -80.9 J/(mol K))",
    ),
    "k_channel_ref_cm_s": (
        "cm/s",
        "anode channel-side mass-transfer coefficient at F_M_ref, 323.15 K",
        CALIBRATED,
    ),
    "F_M_ref_ccm": (
        unit("F_M_ccm"),
        "reference feed flow of the channel mass transfer",
        "model choice",
    ),
    "channel_flow_exponent": (
        "1",
        "k_channel ~ F_M^exponent (Leveque: 1/3)",
        "M. A. Leveque (1928); laminar developing concentration layer",
    ),
    "k_diffusion_layer_ref_cm_s": (
        "cm/s",
        "anode diffusion-layer mass-transfer coefficient D_eff/delta at 323.15 K",
        CALIBRATED,
    ),
    "E_diffusion_K": ("K", "activation temperature of methanol diffusion in water", _SCOTT),
    "membrane_thickness_cm": (
        "cm",
        "membrane thickness (Nafion 117 assumed)",
        "DuPont Nafion 117 data sheet (178 um)",
    ),
    "D_membrane_ref_cm2_s": (
        "cm2/s",
        "methanol diffusivity in the membrane at 323.15 K",
        CALIBRATED,
    ),
    "E_membrane_K": ("K", "activation temperature of methanol diffusion in the membrane", _SCOTT),
    "drag_water_ref": (
        "1",
        "electro-osmotic drag coefficient of water at 323.15 K",
        _GARCIA + " (2.9 at 333 K); X. Ren et al., J. Electrochem. Soc. 147 (2000) 92",
    ),
    "E_drag_K": ("K", "temperature dependence of the drag coefficient", _GARCIA),
    "c_water_mol_L": (
        unit("C_M_mol_L"),
        "water concentration of the dilute feed",
        "liquid water, 55.5 mol/L",
    ),
    "j0_anode_ref_A_cm2": (
        unit("j_A_cm2"),
        "anode exchange current density at c_ref, 323.15 K (geometric)",
        CALIBRATED,
    ),
    "alpha_anode": ("1", "anode transfer coefficient", CALIBRATED),
    "order_anode": ("1", "reaction order of methanol oxidation", CALIBRATED),
    "E_anode_K": ("K", "activation temperature of methanol oxidation (35.57 kJ/mol)", _GARCIA),
    "c_ref_mol_L": (
        unit("C_M_mol_L"),
        "reference methanol concentration of the kinetics",
        "model choice",
    ),
    "j0_cathode_ref_A_cm2": (
        unit("j_A_cm2"),
        "cathode exchange current density at 323.15 K in air (geometric)",
        CALIBRATED,
    ),
    "alpha_cathode": ("1", "effective cathode transfer coefficient (mixed potential)", CALIBRATED),
    "E_cathode_K": ("K", "activation temperature of oxygen reduction", CALIBRATED),
    "x_O2_air": ("1", "oxygen mole fraction of dry air", "ISO 2533 standard atmosphere"),
    "h_O2_mol_s_cm2": (
        "mol/(s cm2)",
        "cathode O2 mass-transfer coefficient at F_A_ref (per mole fraction)",
        CALIBRATED,
    ),
    "F_A_ref_sccm": (
        unit("F_A_sccm"),
        "reference air flow of the cathode mass transfer",
        "model choice",
    ),
    "h_O2_flow_exponent": ("1", "h_O2 ~ F_A^exponent (convection and water removal)", CALIBRATED),
    "asr_ref_ohm_cm2": (
        unit("asr_ohm_cm2"),
        "area-specific resistance at 323.15 K",
        "fitted to the paper's resistance sub-model k5 exp(k6/T + k7), 298-343 K",
    ),
    "E_asr_K": (
        "K",
        "activation temperature of the ASR",
        "fitted to the paper's resistance sub-model (equals k6)",
    ),
    "degradation_rate_V_h": (
        "V/h",
        "voltage loss per operating hour, uniform in j",
        "bench choice (early-life DMFC decay is 0.1-1 mV/h)",
    ),
}


def parameters_document(p: BenchParameters, calibration: dict | None = None) -> dict:
    """The YAML document of a parameter set (values, units, descriptions, citations)."""
    doc = {
        "name": p.name,
        "citation": p.citation
        or "dmfcflow virtual DMFC bench; literature values and a calibration to " + _PAPER,
        "parameters": {},
        "provenance": dict(p.provenance),
    }
    for f in physical_fields():
        unit, description, citation = PARAMETER_INFO[f]
        value = getattr(p, f)
        doc["parameters"][f] = {
            "value": int(value) if f == "n_segments" else float(value),
            "unit": unit,
            "description": description,
            "citation": citation,
        }
    if calibration is not None:
        doc["provenance"]["calibration"] = calibration
    return doc


def write_bench_parameters(p: BenchParameters, path, calibration: dict | None = None) -> None:
    """Write ``p`` as a bench parameter YAML file (deterministic text)."""
    text = yaml.safe_dump(parameters_document(p, calibration), sort_keys=False, width=100)
    header = "# Virtual DMFC bench parameter set (dmfcflow.bench). Units in every name.\n"
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    Path(path).write_text(header + text)
