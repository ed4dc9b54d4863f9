"""The controller blocks: fuzzy PID, PID, feed-forward model term, disturbance estimator, redundancy resolution, trajectory."""
