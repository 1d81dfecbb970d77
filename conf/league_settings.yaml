# Settings of every rlns entry of the CEC 2013 league (rlns/league/table.py ALGORITHMS), and where each
# comes from: docs/league_settings.md gives the evidence per entry. Data, read by
# rlns.league.settings.load() (one row per entry) for the league's "settings source" column.
#   population: what budget.population=null resolves to under +experiment=cec2013:
#     suite_rule  = max(algorithm.min_population(), MaxFEs // 400) (125 / 500 / 1000 by function)
#     <integer>   = the entry's own fixed population on every function (Algorithm.own_population)
#     self_sized  = the method sizes its own populations (the budget's population is not used)
#   basis: published (its authors' settings for this suite) | documented_rule (no published
#     setting for this suite; the rule and why are in docs/league_settings.md) | protocol (the
#     RLNS paper's own hybrids and comparison methods: the project's protocol, kept on purpose)
#   tests/test_league_settings.py checks that every ALGORITHMS entry has a row and that the
#   population column is what the code resolves on every MaxFEs of the suite.
entries:
  ssa_rlns:
    population: suite_rule
    basis: protocol
    parameters: RLNS paper defaults (producers 20 %, vigilantes 20, ST 0.8; Q-learning 0.1 / 0.9)
    settings_source: RLNS paper (Hong, Shen, Pan), CEC 2015 protocol n = 1000; no CEC 2013 setting published
  pso_rlns:
    population: suite_rule
    basis: protocol
    parameters: RLNS paper defaults (w 1.0, c1 = c2 = 1.49445, vmax 0.2, pso_share 0.5)
    settings_source: RLNS paper (Hong, Shen, Pan), CEC 2015 protocol n = 1000; no CEC 2013 setting published
  eo_rlns:
    population: suite_rule
    basis: protocol
    parameters: RLNS paper defaults (a1 5, a2 1, GP 0.5, eo_share 0.5)
    settings_source: RLNS paper (Hong, Shen, Pan), CEC 2015 protocol n = 1000; no CEC 2013 setting published
  ssa:
    population: suite_rule
    basis: protocol
    parameters: Xue & Shen 2020 (producers 20 %, vigilantes 20, ST 0.8)
    settings_source: RLNS paper's comparison protocol; Xue & Shen 2020 publish no niching-suite setting
  pso:
    population: suite_rule
    basis: protocol
    parameters: w 1.0, c1 = c2 = 1.49445, vmax 0.2 (the RLNS paper's PSO)
    settings_source: RLNS paper's comparison protocol; gbest PSO has no niching-suite setting
  eo:
    population: suite_rule
    basis: protocol
    parameters: Faramarzi et al. 2020 (a1 2, a2 1, GP 0.5)
    settings_source: RLNS paper's comparison protocol; Faramarzi et al. 2020 publish no niching-suite setting
  cde:
    population: suite_rule
    basis: documented_rule
    parameters: Qu, Suganthan & Liang 2012 (F 0.9, CR 0.9, m by their schedule)
    settings_source: suite rule; NCDE (TEVC 2012) predates the suite and publishes no setting for it
  crowding_de:
    population: 100
    basis: documented_rule
    parameters: Thomsen 2004 (F 0.5, CR 0.9, CF = n, DE/rand/1/bin)
    settings_source: fixed n = 100; the CEC 2013 CDE baseline's own n is unpublished, n = 100 reproduces its profile (docs/league_settings.md)
  clpso:
    population: suite_rule
    basis: documented_rule
    parameters: Liang et al. 2006 (c 1.49445, w 0.9 -> 0.4, m 7, Pc 0.05-0.5)
    settings_source: suite rule; CLPSO's published sizes (10 / 40) are for unimodal global optimisation
  cnmm:
    population: suite_rule
    basis: documented_rule
    parameters: reconstruction (docs/algorithms/cnmm.md)
    settings_source: suite rule; the CNMM paper (Zou et al. 2020) was not available to read its settings
  wsa_ic:
    population: suite_rule
    basis: documented_rule
    parameters: Zeng et al. 2020 (rho0 2, eta 0, T_s 100 per dimension, threshold 0.1)
    settings_source: suite rule; the authors' demo uses 60 whales, not a setting published for this suite
  random_search:
    population: suite_rule
    basis: documented_rule
    parameters: none
    settings_source: suite rule (a baseline without a source)
  hillvallea:
    population: self_sized
    basis: published
    parameters: parameter-free (tolerance 1e-5)
    settings_source: HillVallEA's own population rules (Maree et al. GECCO 2018, its CEC 2013 entry)
  hillvallea_rlns:
    population: self_sized
    basis: documented_rule
    parameters: HillVallEA's rules; RLNS core t_q2 0.8, tail 0.05
    settings_source: the project's hybrid; HillVallEA's published population rules (Maree et al. GECCO 2018) reused
  ssa_rlns_hv:
    population: suite_rule
    basis: protocol
    parameters: SSA-RLNS defaults, pull 0.3, rlns_share 0.5; HillVallEA's rules after the hand-over
    settings_source: suite rule for its SSA-RLNS phase (as ssa_rlns); HillVallEA's own rules for the rest
  rs_cmsa:
    population: self_sized
    basis: published
    parameters: expected_minima 10 (not the suite's number), lambda_0 = floor(3 sqrt(D)), taboo factor and constants of the 2017 entry
    settings_source: RS-CMSA-ES (Ahrari, Deb, Preuss, Evol. Comput. 25(3), 2017) and its 2017 competition code's defaults (docs/algorithms/rs_cmsa.md)
  rs_cmsa_esii:
    population: self_sized
    basis: published
    parameters: the 2022 option defaults (no expected number of minima)
    settings_source: RS-CMSA-ESII (Ahrari, Elsayed, Sarker, Essam, IEEE TEVC 26(3), 2022; GECCO 2020 entry) defaults (docs/algorithms/rs_cmsa.md)
