"""smtplan-amao: an SMT-based PDDL+ planner with an exact validator."""

__version__ = "0.1.0"
