//! Viscoelastic stick–slip wall models (the paper's Algorithm 1 and a well-posed Kelvin–Voigt–Coulomb model).
