# Relay (issue 23's moonshot): HillVallEA (or SSA-RLNS-HV: first=ssa_rlns_hv) on `share` of the evaluation
# budget, then RS-CMSA-ESII from its answer's global minima for the rest (rlns/algorithms/relay.py,
# docs/algorithms/rs_cmsa.md "The moonshot"). Needs an evaluation budget. Parameters: the Params dataclass of
# the _target_ (RS-CMSA-ESII's, first, share).
_target_: rlns.algorithms.relay.Relay
