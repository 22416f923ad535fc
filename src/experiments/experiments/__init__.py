"""experiments: the rig that reproduces the thesis on the simulator, ROS-free (no rclpy).

It sits above the product packages and arm_sim and is imported by nothing but the ``basesense``
command line, the tests and the benchmarks.

Modules::

    paths           the one config root (config/, runs/)
    plan            RunPlan: the node parameters and sim time of one controller's run; params files
    twin            the one offline closed loop (simulator + controller, the nodes' lockstep contract)
    twin_catalog    the offline twin of a catalog experiment (tests: twin = DDS run)
    tuning          the fair tuning of the position controllers (``python -m experiments.tuning``)
    catalog         the position experiments of ``basesense experiment`` (thesis ch. 2) and the registry
    force_catalog   the force experiments (thesis ch. 3)
    force_bench     the offline force bench: set-up, closed loop, the three experiments
    force_measures  step response and force resolution measures on plain time series
    force_tuning    the fair tuning of the force laws
    force_report    ``python -m experiments.force_report``: the offline force experiments
    metrics, plots, results, series   analysis of runs: measures, PNG plots, results.json, bag series
    circle_fit      centre and plane of a circle or arc of points
    ident_sim       simulated identification data (rest stops, driven stops, tracking)
    ident_thesis    the thesis' identification set-ups on the simulator (ch. 4)
    calibration_rig a simulated calibration rig (App. B)
"""
