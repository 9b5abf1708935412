"""Built-in vehicle models, each with its source and parameter choices (SI units).

- ``wheelset``: one wheelset restrained to the track by a lateral and a yaw spring, conical
  wheels: the closed-form case (Wickens 2003, ch. 3).
- ``wickens``: Wickens' two-axle bogie, two wheelsets coupled directly by a shear stiffness
  Ks and a bending stiffness Kb (Wickens 1965; seed paper fig. 1b), with the Manchester
  bogie's wheelsets and its Ks, Kb (Iwnicki 1998) on conical wheels.
- ``bogie6``: the seed paper's six-DOF bogie (y1, ψ1, y2, ψ2, y, ψ): two wheelsets and a frame,
  primary stiffnesses Kx, Ky per axlebox, the frame held by a lateral and a yaw secondary
  stiffness and damping to a fixed car body; conical wheels with a flange clearance (a stiff
  dead-zone spring) and the saturating SHE creep law. Parameters are our choice (the seed
  does not publish them all) for a passenger bogie; see ``docs/vehicle.md``.
- ``alonso_gimenez``: the bogie on which Alonso & Giménez compare the methods (their
  section 2, the Wickens form): two wheelsets (y1, ψ1, y2, ψ2) coupled by Ks and Kb, conical
  wheels, SHE with spin and gravitational stiffness off, the flange a dead-zone spring. The
  paper does not publish its parameters: :data:`ALONSO_GIMENEZ` is a FIT to its Table 1
  (``docs/alonso_gimenez.md``).
- ``coach``: the Manchester benchmark vehicle 1 (Iwnicki 1998/1999): car body, two frames,
  four wheelsets on S1002 / 60E1 1:40, gauge 1435 mm, with its secondary suspension and
  lateral bump stops.
- ``coach_yd``: ``coach`` with hydraulic yaw dampers (blow-off, series stiffness), assumed
  typical parameters (:data:`YAW_DAMPER`).
- ``dtu_cooperrider``: the car on two Cooperrider bogies of DYTSI (DTU), its straight-track
  bifurcation case, on DYTSI's own RSGEO contact table (read from ``contact.table_file``: the
  table is LGPL-3.0 data and is not shipped; see ``docs/validation.md``).

References
----------
Wickens, A. H. (1965). The dynamic stability of railway vehicle wheelsets and bogies having
profiled wheels. *Int. J. Solids Struct.* 1, 319-341.
Iwnicki, S. (1998). Manchester benchmarks for rail vehicle simulation. *Veh. Syst. Dyn.* 30,
295-313; supplement 31 (1999).
Alonso, A., Giménez, J. G. (seed paper): the quasilinear (first-harmonic) method.
Bigoni, D. DYTSI, DYnamics Train SImulator (Technical University of Denmark, LGPL-3.0),
repository ``daniele-bigoni/dytsi`` at commit 8c3d6003bc24cbd91ce59ebab10af013dea99d8e:
``src/Models/CooperriderOrthogonalModel.cpp``, ``src/GeneralModel/WheelSetComponent.cpp``,
``input/inputBifurcation-Cooperrider-straight.xml``, ``input/RSGEO/1o40/RSGEO.dat``.
"""

from __future__ import annotations

import copy
from typing import Any

# Manchester benchmark vehicle 1 (Iwnicki 1998; Veh. Syst. Dyn. suppl. 31, 1999) ------------
_MB = {
    "body_mass": 32000.0, "body_roll": 56800.0, "body_yaw": 1.97e6, "body_z": 1.8,
    "frame_mass": 2615.0, "frame_roll": 1722.0, "frame_yaw": 3067.0, "frame_z": 0.6,
    "ws_mass": 1813.0, "ws_yaw": 1120.0, "r0": 0.46,
    "bogie_semi_spacing": 9.5, "semi_wheelbase": 1.28, "primary_y": 1.0, "secondary_y": 1.0,
    "primary_k": [31.391e6, 3.884e6, 1.22e6], "primary_c": [15.0e3, 2.0e3, 4.0e3],
    "secondary_k": [0.16e6, 0.16e6, 0.43e6], "secondary_c": [0.0, 32.0e3, 20.0e3],
    "secondary_z": 0.8275, "secondary_yaw_k": 10.5e3, "anti_roll_k": 940.0e3,
    "stop_u": [0.025, 0.030, 0.035, 0.040, 0.045, 0.050, 0.055, 0.060, 0.065],
    "stop_f": [0.0, 600.0, 1760.0, 3730.0, 6870.0, 11580.0, 17170.0, 29200.0, 230000.0],
}


def _wheelset_model() -> dict[str, Any]:
    return {
        "name": "wheelset",
        "description": "single wheelset restrained to the track by lateral and yaw springs",
        "source": "closed form: Wickens (2003) Fundamentals of rail vehicle dynamics, ch. 3",
        "contact": {"profile": "conical", "conicity": 0.05, "rolling_radius": 0.46,
                    "contact_half_distance": 0.75, "law": "linear", "spin": False,
                    "gravitational_stiffness": False},
        "wheelsets": [{"name": "ws", "mass": 1813.0, "yaw_inertia": 1120.0, "x": 0.0,
                       "wheel_load": 55.0e3}],
        "springs": [
            {"name": "lateral", "between": ["ws", "ground"], "at": [0.0, 0.0, 0.46],
             "stiffness": [0.0, 1.0e6, 0.0]},
            {"name": "longitudinal", "between": ["ws", "ground"], "at": [0.0, 1.0, 0.46],
             "mirror": True, "stiffness": [2.5e6, 0.0, 0.0]},
        ],
    }


def _wickens_model() -> dict[str, Any]:
    a = _MB["semi_wheelbase"]
    kx, ky = _MB["primary_k"][0], _MB["primary_k"][1]
    d = _MB["primary_y"]
    shear = 2.0 * d * d * kx * ky / (d * d * kx + a * a * ky)
    bending = 2.0 * kx * d * d
    return {
        "name": "wickens",
        "description": "Wickens' two-axle bogie: wheelsets coupled by shear and bending stiffness",
        "source": "Wickens (1965); Ks, Kb of the Manchester bogie (Iwnicki 1998)",
        "contact": {"profile": "conical", "conicity": 0.15, "rolling_radius": _MB["r0"],
                    "law": "linear"},
        "wheelsets": [
            {"name": "ws1", "mass": _MB["ws_mass"], "yaw_inertia": _MB["ws_yaw"], "x": a,
             "wheel_load": 55.0e3},
            {"name": "ws2", "mass": _MB["ws_mass"], "yaw_inertia": _MB["ws_yaw"], "x": -a,
             "wheel_load": 55.0e3},
        ],
        "couplings": [{"name": "primary", "between": ["ws1", "ws2"], "shear_stiffness": shear,
                       "bending_stiffness": bending}],
    }


def _bogie6_model() -> dict[str, Any]:
    a = 1.25
    r0 = 0.45
    return {
        "name": "bogie6",
        "description": "six-DOF bogie (y1, psi1, y2, psi2, y, psi), conical wheels with flange "
                       "clearance, saturating creep law",
        "source": "seed paper (Alonso & Gimenez) bogie, parameters chosen for a passenger bogie",
        "contact": {"profile": "conical", "conicity": 0.15, "rolling_radius": r0,
                    "contact_half_distance": 0.75, "rail_head_radius": 0.3,
                    "flange_clearance": 0.006, "flange_stiffness": 1.0e7,
                    # μ = 0.2 (moist rail) and the stiff primary below (20 MN/m per axlebox)
                    # make the creep forces saturate on flange-bounded cycles, so that the
                    # nonlinear critical speed falls with the clearance (docs/nonlinear.md §7)
                    "law": "she", "friction": 0.2, "table_half_width": 0.03},
        "wheelsets": [
            {"name": "ws1", "mass": 1500.0, "yaw_inertia": 700.0, "x": a, "wheel_load": 60.0e3},
            {"name": "ws2", "mass": 1500.0, "yaw_inertia": 700.0, "x": -a, "wheel_load": 60.0e3},
        ],
        "bodies": [{"name": "frame", "mass": 2500.0, "yaw_inertia": 2500.0, "x": 0.0, "z": r0,
                    "dofs": ["y", "psi"]}],
        "springs": [
            {"name": f"primary_{ws}", "between": ["frame", ws], "at": [x, 1.0, r0],
             "mirror": True, "stiffness": [20.0e6, 3.0e6, 0.0]}
            for ws, x in (("ws1", a), ("ws2", -a))
        ] + [
            {"name": "secondary", "between": ["frame", "ground"], "at": [0.0, 1.0, r0],
             "mirror": True, "stiffness": [0.15e6, 0.15e6, 0.0], "damping": [0.0, 10.0e3, 0.0]},
        ],
    }


#: the fitted parameters of ``alonso_gimenez`` (SI units). Alonso & Giménez print the equations
#: of their bogie but not its numbers; these were FITTED (issue 13, phase 1) so that the linear
#: critical speed is 138 km/h and time integration reproduces their Table 1 (the critical speed
#: falling with the clearance through creep saturation alone): a least-squares fit of the
#: quasilinear speeds at A = C (the fold of this bogie's branch) at the eight clearances, with
#: Kx = 60 MN/m and λ = 1/20 fixed and Ky, μ fitted, then confirmed by time integration. The
#: table pins down only two combinations: the linear critical speed (masses, stiffnesses,
#: load, geometry) and the saturation rate (mainly λ/μ); other sets along those families fit
#: equally well. The shape needs a stiff primary (critical speed ∝ creep coefficient), so Kx
#: is 1.5x the top of the usual passenger range, Ky at its top, and wheel load, wheelset mass,
#: wheelbase and radius at the edges of theirs (docs/alonso_gimenez.md). Ks, Kb follow from
#: Kx, Ky, dk, s by Wickens' formulas.
ALONSO_GIMENEZ = {
    "wheelset_mass": 2200.0,        # [kg]
    "wheelset_yaw_inertia": 1400.0,  # [kg m^2]
    "primary_kx": 60.0e6,           # primary longitudinal stiffness per axlebox [N/m]
    "primary_ky": 14.65e6,          # primary lateral stiffness per axlebox [N/m]
    "primary_semi_spacing": 1.0,    # dk, lateral semi-spacing of the axleboxes [m]
    "semi_wheelbase": 1.0,          # s [m]
    "conicity": 0.05,               # λ, cone 1:20 [-]
    "rolling_radius": 0.43,         # r0 [m]
    "contact_half_distance": 0.75,  # b0 [m]
    "wheel_load": 40.0e3,           # Q [N]
    "friction": 0.264,              # μ [-]
    "rail_head_radius": 0.3,        # R [m]
    "flange_stiffness": 1.0e7,      # [N/m]
    "flange_clearance": 0.006,      # C [m] (Table 1: 0.5 to 20 mm)
    "table_half_width": 0.03,       # [m]: runs from C + 2 mm up to C = 20 mm
}


def wickens_couplings(kx: float, ky: float, dk: float, s: float) -> tuple[float, float]:
    """Wickens' shear and bending stiffnesses of a two-axle bogie [N/m], [N m/rad].

    Ks = 2 dk² Kx Ky / (dk² Kx + s² Ky), Kb = 2 Kx dk², from the primary stiffnesses per
    axlebox Kx, Ky [N/m], their lateral semi-spacing dk [m] and the semi-wheelbase s [m].

    References
    ----------
    Wickens, A. H. (1965), see the module; Alonso, A., Giménez, J. G., section 2.
    """
    shear = 2.0 * dk * dk * kx * ky / (dk * dk * kx + s * s * ky)
    return shear, 2.0 * kx * dk * dk


def _alonso_gimenez_model() -> dict[str, Any]:
    p = ALONSO_GIMENEZ
    a = p["semi_wheelbase"]
    shear, bending = wickens_couplings(p["primary_kx"], p["primary_ky"],
                                       p["primary_semi_spacing"], a)
    return {
        "name": "alonso_gimenez",
        "description": "Alonso & Gimenez's bogie (Wickens form: y1, psi1, y2, psi2; Ks, Kb), "
                       "conical wheels, SHE, no spin, no gravitational stiffness, flange at "
                       "the clearance; parameters FITTED to the paper's Table 1 (not published)",
        "source": "Alonso & Gimenez, section 2 (equations) and Table 1; parameters fitted "
                  "(issue 13): Kx 60, Ky 14.65 MN/m, lambda 0.05, mu 0.264, Q 40 kN "
                  "(docs/alonso_gimenez.md)",
        "contact": {"profile": "conical", "conicity": p["conicity"],
                    "rolling_radius": p["rolling_radius"],
                    "contact_half_distance": p["contact_half_distance"],
                    "rail_head_radius": p["rail_head_radius"],
                    "flange_clearance": p["flange_clearance"],
                    "flange_stiffness": p["flange_stiffness"],
                    "law": "she", "friction": p["friction"], "spin": False,
                    "gravitational_stiffness": False,
                    "table_half_width": p["table_half_width"]},
        "wheelsets": [
            {"name": name, "mass": p["wheelset_mass"], "yaw_inertia": p["wheelset_yaw_inertia"],
             "x": x, "wheel_load": p["wheel_load"]}
            for name, x in (("ws1", a), ("ws2", -a))
        ],
        "couplings": [{"name": "primary", "between": ["ws1", "ws2"], "shear_stiffness": shear,
                       "bending_stiffness": bending}],
    }


def _coach_wheel_load() -> float:
    """Static wheel load of the Manchester coach [N]: its total weight over its 8 wheels."""
    m = _MB
    return (m["body_mass"] + 2 * m["frame_mass"] + 4 * m["ws_mass"]) * 9.81 / 8


def _coach_model() -> dict[str, Any]:
    m = _MB
    s, a, r0 = m["bogie_semi_spacing"], m["semi_wheelbase"], m["r0"]
    wheelsets, bodies, springs, rot, stops = [], [], [], [], []
    bodies.append({"name": "body", "mass": m["body_mass"], "roll_inertia": m["body_roll"],
                   "yaw_inertia": m["body_yaw"], "x": 0.0, "z": m["body_z"],
                   "dofs": ["y", "phi", "psi"]})
    for frame, xf in (("frame1", s), ("frame2", -s)):
        bodies.append({"name": frame, "mass": m["frame_mass"], "roll_inertia": m["frame_roll"],
                       "yaw_inertia": m["frame_yaw"], "x": xf, "z": m["frame_z"],
                       "dofs": ["y", "phi", "psi"]})
        springs.append({"name": f"secondary_{frame}", "between": ["body", frame],
                        "at": [xf, m["secondary_y"], m["secondary_z"]], "mirror": True,
                        "stiffness": list(m["secondary_k"]), "damping": list(m["secondary_c"])})
        rot.append({"name": f"secondary_yaw_{frame}", "between": ["body", frame], "dof": "psi",
                    "stiffness": m["secondary_yaw_k"]})
        rot.append({"name": f"anti_roll_{frame}", "between": ["body", frame], "dof": "phi",
                    "stiffness": m["anti_roll_k"]})
        stops.append({"name": f"bump_stop_{frame}", "between": ["body", frame],
                      "at": [xf, 0.0, m["secondary_z"]], "clearance": m["stop_u"][0],
                      "displacement": list(m["stop_u"]), "force": list(m["stop_f"])})
        for k, xw in ((1, xf + a), (2, xf - a)):
            name = f"ws{2 * (0 if xf > 0 else 1) + k}"
            wheelsets.append({"name": name, "mass": m["ws_mass"], "yaw_inertia": m["ws_yaw"],
                              "x": xw})
            springs.append({"name": f"primary_{name}", "between": [frame, name],
                            "at": [xw, m["primary_y"], r0], "mirror": True,
                            "stiffness": list(m["primary_k"]), "damping": list(m["primary_c"])})
    return {
        "name": "coach",
        "description": "Manchester benchmark vehicle 1 (passenger coach) on S1002 / 60E1 1:40",
        "source": "Iwnicki (1998) Veh. Syst. Dyn. 30, 295-313; suppl. 31 (1999)",
        "contact": {"profile": "real", "wheel": "S1002", "rail": "60E1", "gauge": 1.435,
                    "inclination": 1.0 / 40.0, "flange_back_spacing": 1.360,
                    "rolling_radius": r0, "law": "she", "friction": 0.3,
                    "table_half_width": 0.012,
                    # elastic contact (Kik-Piotrowski: Piotrowski & Kik 2008, Veh. Syst. Dyn.
                    # 46, 27-48; docs/geometry.md): the rigid S1002/60E1 contact point jumps
                    # near y = 0.2 mm (two-point contact at the tread centre); the contact
                    # patch, some 20 mm wide there, spreads the jump. The raw rigid table is
                    # `--set contact.contact_model=rigid` (table_smoothing is then 0), the
                    # earlier 1 mm-smoothed rigid table `--set contact.contact_model=rigid
                    # --set contact.table_smoothing=0.001` (docs/vehicle.md).
                    "contact_model": "elastic", "table_smoothing": 0.0,
                    "elastic_wheel_load": _coach_wheel_load(),
                    # the Taylor face at y = 0 (the patch makes the table smooth there);
                    # contact.linearisation=harmonic gives the usual equivalent-conicity
                    # practice at linearisation_amplitude (3 mm)
                    "linearisation": "derivative", "linearisation_amplitude": 0.003},
        "wheelsets": wheelsets,
        "bodies": bodies,
        "springs": springs,
        "rotational_springs": rot,
        "stops": stops,
    }


#: yaw dampers of the ``coach_yd`` variant: one per side and bogie, longitudinal, between the
#: car body and the frame at ±1.3 m. The model (a bilinear dashpot with blow-off in series with
#: a stiffness) follows Alonso, Giménez & Gómez (2011); the numbers are ASSUMED typical values
#: for a passenger coach (the Manchester benchmark vehicle 1 has no yaw dampers): c1 = 100 kN s/m
#: up to a blow-off force of 3 kN (3 cm/s), 5 kN s/m beyond, series stiffness 5 MN/m. The
#: blow-off force was lowered from 5 to 3 kN (the low end of the usual 3-10 kN) so that it acts
#: on the hunting cycles of 2.5 mm and more (docs/suspension.md: at the critical speed itself, a
#: supercritical Hopf point, the cycle and the damper force tend to zero: no blow-off there).
YAW_DAMPER = {"series_stiffness": 5.0e6, "damping": 100.0e3, "blowoff_force": 3.0e3,
              "damping_after": 5.0e3, "lateral_position": 1.3, "height": 0.6}


def _coach_yaw_damper_model() -> dict[str, Any]:
    params = _coach_model()
    params["name"] = "coach_yd"
    params["description"] = ("Manchester benchmark vehicle 1 with yaw dampers (assumed typical "
                             "parameters)")
    params["source"] += "; yaw dampers: Alonso, Gimenez & Gomez (2011), values assumed"
    yd = YAW_DAMPER
    params["dampers"] = [
        {"name": f"yaw_damper_{frame}", "kind": "maxwell", "between": ["body", frame],
         "at": [xf, yd["lateral_position"], yd["height"]], "direction": "x", "mirror": True,
         "series_stiffness": yd["series_stiffness"], "damping": yd["damping"],
         "blowoff_force": yd["blowoff_force"], "damping_after": yd["damping_after"]}
        for frame, xf in (("frame1", _MB["bogie_semi_spacing"]),
                          ("frame2", -_MB["bogie_semi_spacing"]))
    ]
    return params


# DYTSI's Cooperrider car (CooperriderOrthogonalModel + inputBifurcation-Cooperrider-straight.xml)
_DTU = {
    "body_mass": 44388.0, "body_roll": 2.80e5, "body_yaw": 5.0e5,
    "frame_mass": 2918.9, "frame_roll": 6780.0, "frame_yaw": 6780.0,
    "ws_mass": 1022.0, "ws_yaw": 678.0,
    "ws_spin": 80.0,  # the wheelset's moment of inertia about its axle (DYTSI's I_y) [kg m^2]
    "r0": 0.425, "a": 0.75, "h1": 0.0762, "h2": 1.5584, "l1": 0.30, "l2": 0.30, "l3": 0.30,
    "v1": 0.6488, "v2": 0.30, "v4": 0.3096, "u1": 7.5, "u2": 1.074, "s1": 0.62,
    "s2": 0.6584, "s3": 0.68,
    "k1": 1.823e6, "k2": 3.646e6, "k3": 3.646e6, "k4": 1.823e5, "k5": 3.333e5,
    "k6": 9.0335e5, "D1": 2.0e4, "D2": 2.92e4, "D6": 1.66669e5,
    #: G as DYTSI codes it: E / (2 (1 - nu)) with E = 2.1e11 Pa, nu = 0.27 (the physical
    #: E / (2 (1 + nu)) is 8.27e10 Pa: ``--set contact.shear_modulus=8.27e10``)
    "shear_modulus": 2.1e11 / (2.0 * 0.73),
}
#: the physical combined shear modulus of steel with DYTSI's E and nu: E / (2 (1 + nu)) [Pa]
DTU_PHYSICAL_SHEAR_MODULUS = 2.1e11 / (2.0 * 1.27)


def _dtu_cooperrider_model() -> dict[str, Any]:
    """DYTSI's Cooperrider car as a lateral model (docs/validation.md lists what it drops).

    Every DYTSI suspension element is a single-axis link (its force along one axis of the
    track, from the relative displacement of its two points along that axis); for small
    motions each is a linear spring/damper along that axis at its points. The lateral model
    keeps, per link: lateral links -> lateral stiffness at the link's height (their lateral
    spacing does not matter); longitudinal links -> yaw stiffness k y² about each body (and
    the frames' relative yaw); vertical links -> roll stiffness k y² (frames on wheelsets,
    body on frames).
    """
    d = _DTU
    r0, zf = d["r0"], d["r0"] + d["h1"]
    zb = zf + d["h2"]
    z_sec_lat = zb - (d["h2"] - d["s2"])  # = zf + s2: both ends of the secondary lateral link
    y_sec_lat = d["a"] + d["l1"] + d["l2"] + 0.5 * d["l3"]
    y_yaw = d["a"] + d["l1"] + d["l2"] + 0.5 * d["l3"]
    total = d["body_mass"] + 2 * d["frame_mass"] + 4 * d["ws_mass"]
    q = total * 9.81 / 8.0
    bodies = [{"name": "body", "mass": d["body_mass"], "roll_inertia": d["body_roll"],
               "yaw_inertia": d["body_yaw"], "x": 0.0, "z": zb, "dofs": ["y", "phi", "psi"]}]
    springs, wheelsets = [], []
    for frame, xf in (("frame1", d["u1"]), ("frame2", -d["u1"])):
        bodies.append({"name": frame, "mass": d["frame_mass"], "roll_inertia": d["frame_roll"],
                       "yaw_inertia": d["frame_yaw"], "x": xf, "z": zf,
                       "dofs": ["y", "phi", "psi"]})
        springs += [
            {"name": f"secondary_lateral_{frame}", "between": ["body", frame],
             "at": [xf, y_sec_lat, z_sec_lat], "mirror": True,
             "stiffness": [0.0, d["k4"], 0.0], "damping": [0.0, d["D2"], 0.0]},
            {"name": f"secondary_vertical_{frame}", "between": ["body", frame],
             "at": [xf, d["s3"], zf + d["v1"] + d["v2"]], "mirror": True,
             "stiffness": [0.0, 0.0, d["k5"]], "damping": [0.0, 0.0, d["D1"]]},
            {"name": f"secondary_longitudinal_{frame}", "between": ["body", frame],
             "at": [xf, y_yaw, zf], "mirror": True,
             "stiffness": [d["k6"], 0.0, 0.0], "damping": [d["D6"], 0.0, 0.0]},
        ]
        for k, xw in ((1, xf + d["u2"]), (2, xf - d["u2"])):
            name = f"ws{2 * (0 if xf > 0 else 1) + k}"
            wheelsets.append({"name": name, "mass": d["ws_mass"], "yaw_inertia": d["ws_yaw"],
                              "x": xw, "wheel_load": q, "spin_inertia": d["ws_spin"]})
            springs += [
                {"name": f"primary_lateral_{name}", "between": [frame, name],
                 "at": [xw, d["a"] + 0.5 * d["l1"], r0], "mirror": True,
                 "stiffness": [0.0, d["k1"], 0.0]},
                {"name": f"primary_longitudinal_{name}", "between": [frame, name],
                 "at": [xw, d["s1"], r0], "mirror": True, "stiffness": [d["k2"], 0.0, 0.0]},
                {"name": f"primary_vertical_{name}", "between": [frame, name],
                 "at": [xw, d["s1"], zf + d["v1"]], "mirror": True,
                 "stiffness": [0.0, 0.0, d["k3"]]},
            ]
    return {
        "name": "dtu_cooperrider",
        "description": "DYTSI's car on two Cooperrider bogies (DTU), straight track, on its "
                       "RSGEO contact table",
        "source": "DYTSI (D. Bigoni, DTU, LGPL-3.0), daniele-bigoni/dytsi @ 8c3d6003: "
                  "CooperriderOrthogonalModel, inputBifurcation-Cooperrider-straight.xml",
        "gravity": 9.81,
        "contact": {"profile": "table", "table_file": "RSGEO_1o40.dat",
                    "table_format": "rsgeo", "table_wheel_load": q,
                    "rolling_radius": r0, "law": "she", "friction": 0.15,
                    "shear_modulus": d["shear_modulus"], "spin": True, "spin_moment": False,
                    "lateral_creepage": "cosine",
                    "table_half_width": 0.017},
        "wheelsets": wheelsets,
        "bodies": bodies,
        "springs": springs,
    }


BUILTIN = {
    "wheelset": _wheelset_model,
    "wickens": _wickens_model,
    "bogie6": _bogie6_model,
    "alonso_gimenez": _alonso_gimenez_model,
    "coach": _coach_model,
    "coach_yd": _coach_yaw_damper_model,
    "dtu_cooperrider": _dtu_cooperrider_model,
}


def builtin_names() -> list[str]:
    """Names of the built-in models."""
    return list(BUILTIN)


def builtin_parameters(name: str) -> dict[str, Any]:
    """A fresh copy of the parameters of built-in model ``name``."""
    if name not in BUILTIN:
        raise ValueError(f"model: unknown built-in {name!r} (built-ins: {', '.join(BUILTIN)})")
    return copy.deepcopy(BUILTIN[name]())
