# Inflow profiles: power law, Ekman layer, measured CSV (libcore/src/inflow.c).
ys_add_cmocka_test(test_inflow SOURCES test_inflow.c CASES
  power_law_identities
  power_law_fit_and_veer
  ekman_defaults
  ekman_veer_nrel_rotor
  ekman_southern_backs
  ekman_ground_limit
  check_fields
  copy_and_free
  fit_shear_errors
  veer_wraps
  csv_good
  csv_crlf_bom
  csv_interp_and_hold
  csv_unwrap_north
  csv_fit_exact_power_law
  csv_half_turns_accumulate
  csv_example_profile
  csv_missing_file
  csv_bad_colcount
  csv_bad_nan
  csv_bad_height_order
  csv_bad_speed_negative
  csv_bad_header_unknown
  csv_bad_header_missing
  csv_bad_unit
  csv_bad_duplicate
  csv_bad_number
  csv_bad_direction_range
  csv_bad_quote
  csv_one_row
  csv_empty
)
# The example profile shipped in examples/ is loaded as a test too, so that it
# cannot drift out of the format the reader accepts.
target_compile_definitions(test_inflow PRIVATE
  YS_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
