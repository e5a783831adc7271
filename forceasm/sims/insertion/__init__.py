"""Peg-in-hole insertion through Pham's compliant wrist, simulated in Drake (Pham 1979, §6.4).

The experiment of Plates 6.1–6.2: a robot flange (the Unimate 2000B, or the drill-press
quill) carries the compliant device of Fig. 6.5 (:mod:`forceasm.sims.wrist`); a cylindrical peg is
welded to the platform with its tip a distance ``compliance_offset_m`` below the
platform centroid O (the compliance centre, §6.3); the flange moves down the nominal
hole axis at a constant speed with a pose error drawn per trial; the hole is a rigid
bore with a 45° chamfer. The thesis prints no success rates, forces or times — every
outcome here is a new, simulated result, an extension beyond the thesis.

Model (world frame: z up, hole axis = z axis, bore top edge at z = 0):

- hole: ``n_segments`` ``Box`` pieces whose inner faces are tangent to the bore radius,
  ``n_segments`` boxes lying behind the 45° chamfer plane and ending on the bore edge,
  running on beyond the chamfer's outer edge (a contact out there means the peg missed
  the chamfer). Point contact sees a ``Mesh`` as its convex hull, hence the convex pieces;
- peg: a ``Cylinder`` welded to the platform; the platform hangs from the flange on
  six ``LinearSpringDamper`` rams (or is welded to it: the rigid baseline);
- flange: on a ``PrismaticJoint`` along z, driven by an implicit PD actuator that
  tracks a constant-speed reference;
- contact: point contact, ``lagged`` approximation (``sap``/``similar`` chatter on
  sliding contacts at this clearance; see the README).

A trial's outcome is ``inserted`` (tip reaches ``target_depth``; a rigid peg inside the
clearance may do so without touching the hole, with a NaN insertion time), ``missed`` (the
peg lands outside the chamfer, or the stroke ends without any contact), ``wedged`` (stuck in two-point contact on opposite walls —
bore or mouth edge — with axial spacing ``l < μ D``, Whitney's wedging geometry) or
``jammed`` (stuck otherwise:
the contact force reaches ``force_limit`` or the stroke ends). Every run records its
maximum penetration; a run whose penetration exceeds ``penetration_fraction`` of
the radial clearance is flagged ``valid = False`` (the rigid idealisation broken). The
contact stiffness is Hertz's for the steel parts (``data/pham1979/contact.toml``), at which
the parts themselves sink further than that bound, so the studies count every run and take
convergence in the step as validity (:func:`halved_steps`).

The package holds the model and the single trial, by responsibility: :mod:`.trial` (the
inputs and the result), :mod:`.model` (the Drake diagram), :mod:`.run` (simulation and
outcome), :mod:`.sampling` (trial spaces, seeded sampling, a pool runner, success rates).
The studies built on it (the §6.4 cells, the convergence check, the sweep and its tables)
are in the checkout's ``sims/pham1979/``: ``python -m forceasm sweep insertion`` runs
them and writes ``data/pham1979/results/insertion_trials.csv`` and ``insertion_cells.csv``.

>>> from forceasm.sims.insertion import TrialSpace, sample_trials
>>> space = TrialSpace(peg_diameter_m=(0.012, 0.012), peg_length_m=(0.025, 0.025),
...                    diametral_clearance_m=(20e-6, 20e-6), lateral_error_m=(1e-3, 1e-3),
...                    tilt_deg=(0.0, 0.0), friction=(0.1, 0.1))
>>> [round(1e3 * abs(complex(*t.lateral_error_m)), 3) for t in sample_trials(space, 2, seed=0)]
[1.0, 1.0]
"""


from forceasm.sims.insertion.trial import (CONTACT_FILE, DATA_FILE, LANDED_FILE, OUTCOMES, STROKES, WRIST_MODELS,
                                           SimSettings,
                                           Trial, TrialResult, halved_steps, landed_wrist, settings_from_data,
                                           target_depth_m,
                                           wrist_for_stiffness, wrist_from_data)
from forceasm.sims.insertion.model import build_model, hole_pieces, plant_config
from forceasm.sims.insertion.run import engine_version, first_chamfer_contact, run_trial
from forceasm.sims.insertion.sampling import (TILT_DIRECTIONS, TrialSpace, direction_of, results_frame, run_trials,
                                              sample_trials, stopped_by, success_rate)
from forceasm.sims.wrist import WristDesign, stiffness_matrix_si

__all__ = ["CONTACT_FILE", "DATA_FILE", "LANDED_FILE", "OUTCOMES", "STROKES", "TILT_DIRECTIONS", "WRIST_MODELS", "SimSettings", "Trial",
           "TrialResult", "TrialSpace", "WristDesign", "build_model", "direction_of", "engine_version",
           "first_chamfer_contact", "halved_steps", "hole_pieces", "landed_wrist", "plant_config", "results_frame", "run_trial",
           "run_trials", "sample_trials", "settings_from_data", "stiffness_matrix_si", "stopped_by", "success_rate", "target_depth_m",
           "wrist_for_stiffness", "wrist_from_data"]
