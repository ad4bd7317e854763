"""The mission as a model: scenario, swarm dynamics, objectives, constraints, the pymoo Problem.

Pure computation over batches of designs (numpy); nothing here reads or writes a file, except
:func:`~pareto_rovers.model.scenario.load_scenario`, which reads one scenario file.
"""
