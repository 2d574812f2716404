# Estimator options for surveys near bridges, quay walls and other structures, over the defaults
# of config/filter/default.yaml (`asvnav filter|run|montecarlo --filter FILE`): the INS models the
# GNSS receiver's correlated position error (multipath off the structures, lasting tens of
# seconds) as three Gauss-Markov states (docs/filter.md, "Correlated GNSS error"). The values are
# assumed, typical of an RTK receiver near structures (the thesis has no such figures); they are
# those of the rtk-degraded scenario's receiver (config/scenarios/rtk-degraded.yaml).
ins:
  gnss_correlated_error:
    sigma_horizontal_m: 0.015          # at RTK fixed, 1 sigma; a float or DGPS fix sees it scaled
    sigma_vertical_m: 0.03             # by its sigma over the fixed one's
    time_constant_s: 30.0
