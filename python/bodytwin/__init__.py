"""bodytwin from Python: models and dynamics, torque muscles, recordings,
joint centres, scaling, inverse kinematics and dynamics, muscle identification, optimal control.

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
)

__all__ = [name for name in dir() if not name.startswith("_")]
