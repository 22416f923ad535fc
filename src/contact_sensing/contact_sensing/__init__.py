"""Whole-arm contact sensing from the one base F/T sensor (issue 14): the residual of the measured base
wrench against the arm's predicted own wrench (:mod:`contact_sensing.residual`), its detection test
(:mod:`contact_sensing.detection`), isolation of the contact on the links' URDF collision geometry
(:mod:`contact_sensing.geometry`, :mod:`contact_sensing.isolation`) and the ``contact_estimator`` node."""
