# Job files and tables: the YAML job reader, FROM:TO:STEP axes, the NetCDF-4
# table (round trip, ncdump, atomic write), the CSV export and the in-process
# sweep's determinism (libcore/src/job.c, table.c, sweep.c).
ys_add_cmocka_test(test_table SOURCES test_table.c TIMEOUT 120
  LIBS PkgConfig::NETCDF
  CASES
  job_parse_demo_yaml
  job_parse_paper_canonical
  job_parse_farm_builtin
  job_parse_full_schema
  job_demo_builtin
  axis_range_inclusive
  axis_range_tiny_step
  job_range_in_yaml
  angle_deg_roundtrip
  job_bad_unknown_key
  job_bad_duplicate_key
  job_bad_missing_key
  job_bad_wrong_type
  job_bad_nonfinite
  job_bad_not_increasing
  job_bad_duplicate_value
  job_bad_empty_axis
  job_bad_yaw_range
  job_bad_veer_range
  job_bad_shear_range
  job_bad_gain
  job_bad_axis_too_long
  job_bad_too_many_points
  job_bad_output_unwritable
  job_bad_name
  job_bad_model_range
  job_bad_yaml_syntax job_bad_hostile_yaml job_model_text_forms
  job_bad_turbine
  netcdf_roundtrip
  netcdf_absolute_gain
  netcdf_ncdump
  netcdf_atomic_write
  netcdf_read_missing
  csv_header_rows
  determinism_order
  k1_power_is_speed_cubed
  sweep_reference_failure
)
# The shipped example jobs are parsed by the tests, so they cannot drift out
# of the schema the reader accepts.
target_compile_definitions(test_table PRIVATE
  YS_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
