"""Closed-form answers: the potential well of radial-thrust missions (:mod:`esail_ocp.analytic.radial`)."""
