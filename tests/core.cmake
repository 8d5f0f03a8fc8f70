# The model: identities, paper results, convergence, BEM C_p, torque balance.
ys_add_cmocka_test(test_core SOURCES test_core.c TIMEOUT 300 CASES
  identity_k1_builtin identity_k1_nrel
  identity_uniform_veer_builtin identity_uniform_veer_nrel
  identity_mirror_builtin identity_mirror_nrel
  identity_zero_yaw_builtin identity_zero_yaw_nrel
  paper_qualitative_nrel
  convergence_builtin convergence_nrel
  cp_bem_nrel
  torque_balance_bracket_builtin torque_balance_bracket_nrel
  torque_balance_no_root prescribed_speeds polar_index_matches_bisection
  field_known_answer shear_asymmetry_sign_nrel solver_failure_statuses blade_short_of_tip
  fast_matches_reference_builtin fast_matches_reference_nrel)
