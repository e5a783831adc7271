"""Drake multibody simulations (and Pinocchio cross-checks) of the fixtures, the
Unimate 5000, Pham's work table and compliant wrist.

Everything here imports ``pydrake``/``pinocchio``; the math they check lives in
:mod:`forceasm`, which never imports them. Every ``MultibodyPlantConfig`` field is
set explicitly (see :func:`forceasm.sims.common.plant_config`), since Drake's defaults
change between releases; the pinned version is ``drake==1.51.1``.
"""
