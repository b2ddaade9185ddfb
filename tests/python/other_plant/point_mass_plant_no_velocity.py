"""PointMassPlantNoVelocity: PointMassPlant without the vel_* outputs (for the controller's
useVelocityInput = false)."""

from point_mass_plant import PointMassPlant


class PointMassPlantNoVelocity(PointMassPlant):
    description = "Kinematic point mass with first-order lags; no velocity outputs"
    velocity_outputs = False
