# The turbine file readers: OpenFAST AirfoilInfo, AeroDyn v15 (main and
# blade), ElastoDyn, ServoDyn, ROSCO DISCON.IN and the turbine YAML. Cases
# that need ../shared/reference skip (77) when it is absent.
ys_add_cmocka_test(test_parsers SOURCES test_parsers.c CASES
  nrel5mw_example nrel_polars inline_yaml mini_deck internal_helpers inline_override
  override_gearbox discon_gearbox_fallback inline_blade_with_aerodyn inline_airfoils_with_aerodyn
  servodyn_vscontrl1 servodyn_rejected servodyn_with_inline_gain yaml_inline_base_ok
  yaml_missing_file yaml_missing_referenced_file yaml_unknown_key yaml_duplicate_key yaml_nan
  yaml_bad_number yaml_syntax yaml_row_count yaml_nonmonotonic yaml_negative_chord
  yaml_bad_airfoil_ref yaml_missing_value yaml_gain_twice polar_span check_names_origin
  aerodyn_missing_file aerodyn_afnames_missing_file aerodyn_row_count aerodyn_nan
  aerodyn_bad_value aerodyn_missing_key aerodyn_incol_unsupported blade_missing_file
  blade_row_count blade_nonmonotonic blade_nan blade_negative_chord blade_afid_range
  blade_missing_key polar_missing_file polar_row_count polar_nonmonotonic polar_nan
  polar_negative_cd polar_missing_key elastodyn_missing_file elastodyn_nan elastodyn_bad_value
  elastodyn_missing_key discon_missing_file discon_nan discon_bad_value discon_missing_key
  discon_gearbox_mismatch)
