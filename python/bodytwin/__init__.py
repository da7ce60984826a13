"""bodytwin from Python: models and dynamics, torque muscles, recordings,
joint centres, scaling, inverse kinematics and dynamics, muscle identification, optimal control,
the lifting and walking studies with their exoskeleton designs.

SI units throughout (m, kg, s, rad, N, N*m), as in the C++ library; every
function's docstring states its units. Errors are one-line exceptions of the
hierarchy Error > InputError > ParseError, Error > ModelError and
Error > NumericalError, with the messages the command-line program prints.
"""

from ._bodytwin import (
    # errors
    Error,
    InputError,
    ParseError,
    ModelError,
    NumericalError,
    # models and dynamics
    Model,
    load_urdf,
    parse_urdf,
    fullbody_template,
    # torque muscles
    Curve,
    TorqueMuscle,
    MuscleSet,
    muscle_data_sets,
    muscle_data_set_muscles,
    muscle_from_data_set,
    fullbody_muscle_set,
    load_muscle_set,
    # recordings and their processing
    Recording,
    ForcePlate,
    read_recording,
    gap_report,
    fill_gaps,
    filter_recording,
    butterworth,
    resample,
    OpenSimTable,
    read_opensim_table,
    # calibration and motion analysis
    joint_centre,
    scale,
    inverse_kinematics,
    inverse_dynamics,
    # torque-muscle identification
    identify_muscles,
    # optimal control
    ocp_examples,
    ocp_example,
    # predictive studies and exoskeleton design
    lifting_study as _lifting_study,
    walking_study as _walking_study,
)



def _read_trajectories(path):
    """trajectories_*.csv as {"columns": names after stage and time, "stage": (rows,) names,
    "time": (rows,) [s], "values": (rows, columns) array in SI}."""
    import numpy as np

    with open(path) as f:
        header = f.readline().rstrip("\n").split(",")
        rows = [line.rstrip("\n").split(",") for line in f if line.strip()]
    values = np.array([[float(x) for x in r[2:]] for r in rows]).reshape(len(rows), len(header) - 2)
    return {
        "columns": header[2:],
        "stage": [r[0] for r in rows],
        "time": np.array([float(r[1]) for r in rows]),
        "values": values,
    }


def _with_trajectories(result, out_dir):
    import os

    result["trajectories"] = {}
    for case in ("no_exo", "exo"):
        path = os.path.join(out_dir, "trajectories_" + case + ".csv")
        if os.path.exists(path):
            result["trajectories"][case] = _read_trajectories(path)
    return result


def lifting_study(model, muscles, out_dir, **options):
    return _with_trajectories(_lifting_study(model, muscles, out_dir, **options), out_dir)


def walking_study(model, muscles, out_dir, **options):
    return _with_trajectories(_walking_study(model, muscles, out_dir, **options), out_dir)


_TRAJECTORIES_DOC = """

Also returns trajectories: per solved case ("no_exo", and "exo" when it was
solved) the rows of trajectories_<case>.csv: stage (names), time (rows,) [s]
and values (rows, columns) under columns (states, controls and outputs in SI:
rad, rad/s, m, N, N*m)."""
lifting_study.__doc__ = _lifting_study.__doc__ + _TRAJECTORIES_DOC
walking_study.__doc__ = _walking_study.__doc__ + _TRAJECTORIES_DOC


def mri_inertia(labels, label_map, model=None, clean=True, progress=None):
    """Segment inertia from a segmented MRI/CT label volume, as `bodytwin mri-inertia`.

    labels: a NIfTI file (.nii or .nii.gz; spacing and orientation from its
    header, metres); label_map: the YAML mapping labels to segments, tissues
    and densities [kg/m^3], with optional registration landmarks (model: a
    Model whose markers they name); clean: the slice-wise clean-up first.
    Returns segments.json as a dict (per segment mass_kg, volume_m3,
    com_scanner_m, inertia_com_scanner_kgm2 about the COM [kg*m^2], principal
    moments and axes, and in the model's segment frame when registered).
    OpenCV and PCL are loaded on the first call only (bodytwin._bodytwin_mri).
    """
    from . import _bodytwin_mri

    return _bodytwin_mri.mri_inertia(labels, label_map, model, clean, progress)


__all__ = [name for name in dir() if not name.startswith("_")]
