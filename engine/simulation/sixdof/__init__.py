"""6-DoF closed-loop simulation: fixed-step RK4, discrete autopilot and guidance, batched."""
