"""auvms-drake: a planar autonomous underwater vehicle-manipulator system in Drake.

Reproduces Londhe et al., "Robust task-space control of an AUVMS by PID-like fuzzy control
scheme with disturbance estimator", Ocean Engineering 139 (2017), as a Drake diagram.
"""

__version__ = "0.1.0"
