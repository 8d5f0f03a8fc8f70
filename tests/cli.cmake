# The command line: help on every verb, output formats, and bad input that
# must give a non-zero exit and a message naming the input and the field.
set(YS_CLI_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data/cli)

foreach(verb point curve)
  add_test(NAME cli.help_${verb} COMMAND yawsweep ${verb} --help)
  set_tests_properties(cli.help_${verb} PROPERTIES TIMEOUT 10
    PASS_REGULAR_EXPRESSION "usage: yawsweep ${verb}.*--rotor-speed.*--induction")
endforeach()
# bench's options are rows too (its figures are scripts/bench.sh's, not a test's).
add_test(NAME cli.help_bench COMMAND yawsweep bench --help)
set_tests_properties(cli.help_bench PROPERTIES TIMEOUT 10
  PASS_REGULAR_EXPRESSION "usage: yawsweep bench.*--turbine PATH.*--accuracy.*--models.*--evidence.*--gains N.*--lookup")

add_test(NAME cli.point_csv_header COMMAND yawsweep point --yaw 10 --format csv)
set_tests_properties(cli.point_csv_header PROPERTIES TIMEOUT 30 PASS_REGULAR_EXPRESSION
  "^yaw_deg,power_ratio,rotor_speed_ratio,torque_ratio,thrust_ratio,status,.*\n10,0\\.9[0-9]*,.*,ok,")
add_test(NAME cli.curve_json COMMAND yawsweep curve --yaw -10:10:10 --shear 0.3 --veer 30
  --format json)
set_tests_properties(cli.curve_json PROPERTIES TIMEOUT 30 PASS_REGULAR_EXPRESSION
  "\"model\": \"default\", \"induction\": \"sector\", \"momentum\": \"unified\", \"skew\": \"pitt-peters\".*\"points\": \\[\\{\"yaw_deg\": -10,.*\"status\": \"ok\"")
add_test(NAME cli.curve_cos_mode COMMAND yawsweep curve --yaw 0:60:60 --rotor-speed cos
  --format csv)
set_tests_properties(cli.curve_cos_mode PROPERTIES TIMEOUT 90 PASS_REGULAR_EXPRESSION
  "\n60,[0-9.e-]+,0\\.50000000000000[0-9]*,")

ys_add_cli_fail_test(yaw_out_of_range "--yaw: 95 is outside \\(-90, 90\\)" point --yaw 95)
ys_add_cli_fail_test(yaw_range_out "--yaw: -90 is outside" curve --yaw -90:0:10)
ys_add_cli_fail_test(yaw_nan "--yaw: 'nan' is not a finite number" point --yaw nan)
ys_add_cli_fail_test(gain_text "--gain: 'x1' is not a number" point --gain x1)
ys_add_cli_fail_test(gain_negative "--gain: -1 must be positive" point --gain -1)
ys_add_cli_fail_test(shear_nan "--shear: 'NaN' is not a finite number" point --shear NaN)
ys_add_cli_fail_test(veer_range "--veer: 200 is outside" point --veer 200)
ys_add_cli_fail_test(unknown_option "unknown option" point --colour red)
ys_add_cli_fail_test(format_bad "--format: 'xml' is not one of" point --format xml)
ys_add_cli_fail_test(status_format_bad "--format: 'csv' is not one of text, json" status --format csv)
ys_add_cli_fail_test(rotor_speed_bad "--rotor-speed: 'fast' is not one of" point --rotor-speed fast)
ys_add_cli_fail_test(ratio_range "--rotor-speed: ratio 3 is outside" point --rotor-speed ratio:3)
ys_add_cli_fail_test(induction_range "--induction: a = 1.5 is outside" point --induction constant:1.5)
ys_add_cli_fail_test(radial_zero "--radial: '0' is not a positive integer" point --radial 0)
ys_add_cli_fail_test(profile_and_shear "--profile and --shear/--veer are exclusive"
  point --shear 0.2 --profile ${YS_CLI_DATA}/bad_profile.csv)
ys_add_cli_fail_test(turbine_missing "nope\\.yaml.*(No such file|cannot open|not found)"
  point --turbine ${YS_CLI_DATA}/nope.yaml)
ys_add_cli_fail_test(turbine_unknown_key "unknown_key\\.yaml:3: colour:"
  point --turbine ${YS_CLI_DATA}/unknown_key.yaml)
ys_add_cli_fail_test(profile_nan "bad_profile\\.csv:3: speed:"
  point --profile ${YS_CLI_DATA}/bad_profile.csv)
ys_add_cli_fail_test(point_range_yaw "point takes one angle" point --yaw -10:10:5)
# --wind-speed: one value for point, a range too for curve, each in (0, 100].
ys_add_cli_fail_test(point_range_wind "--wind-speed: '4:6:1': point takes one wind speed"
  point --wind-speed 4:6:1)
ys_add_cli_fail_test(wind_high "--wind-speed: 120 m/s is outside \\(0, 100\\]" point --wind-speed 120)
ys_add_cli_fail_test(wind_range_high "--wind-speed: 110 m/s is outside" curve --wind-speed 90:110:10)
ys_add_cli_fail_test(wind_zero "--wind-speed: 0 m/s is outside" point --wind-speed 0)
ys_add_cli_fail_test(wind_nan "--wind-speed: 'nan' is not a finite number" curve --wind-speed nan)
ys_add_cli_fail_test(geometry_bad "--geometry: 'bent' is not one of full, flat" point --geometry bent)
ys_add_cli_fail_test(controller_bad "--controller: 'pid' is not one of full, region2" point --controller pid)
ys_add_cli_fail_test(wind_order "--wind-speed: '8:4:1': TO must not be below FROM" curve --wind-speed 8:4:1)
ys_add_cli_fail_test(wind_range_nan "--wind-speed: .*not finite" curve --wind-speed 4:nan:1)
# curve over wind speeds: the wind speed outer, each row with its own.
add_test(NAME cli.curve_wind_csv COMMAND yawsweep curve --model paper --yaw 0:20:20
  --wind-speed 6:9:3 --format csv)
set_tests_properties(cli.curve_wind_csv PROPERTIES TIMEOUT 30 PASS_REGULAR_EXPRESSION
  ",momentum,wind_speed,region0,[^\n]*\n0,1,1,1,1,ok,[^\n]*,6,2,2,0,0,[^,\n]*,[^,\n]*,[^,\n]*,[^,\n]*\n20,0\.[^\n]*,6,2,2,0,0,[^,\n]*,[^,\n]*,[^,\n]*,[^,\n]*\n0,1,1,1,1,ok,[^\n]*,9,2,2,0,0,[^,\n]*,[^,\n]*,[^,\n]*,[^,\n]*\n20,0\.[^\n]*,9,2,2,0,0,[^,\n]*,[^,\n]*,[^,\n]*,[^,\n]*\n$")
ys_add_cli_fail_test(bench_gains_range "bench: --gains: '1' is not an integer in \\[2, 1000\\]"
  bench --gains 1)
ys_add_cli_fail_test(bench_unknown_option "bench: unknown option '--colour'" bench --colour)
ys_add_cli_fail_test(bench_turbine_missing "bench: .*nope\\.yaml.*(No such file|cannot open)"
  bench --turbine ${YS_CLI_DATA}/nope.yaml)

# A measured profile that does not cover the rotor works, with a warning
# naming the file and both height ranges.
add_test(NAME cli.profile_coverage_warning COMMAND yawsweep point --yaw 5
  --profile ${PROJECT_SOURCE_DIR}/examples/profiles/lidar_synthetic_stable.csv)
set_tests_properties(cli.profile_coverage_warning PROPERTIES TIMEOUT 30
  PASS_REGULAR_EXPRESSION "warning: .*lidar_synthetic_stable\\.csv: gates span 40-200 m, the rotor 28-156 m")

# yawsweep turbine: what a turbine file gave and from where.
set(YS_FST_DECK ${CMAKE_CURRENT_SOURCE_DIR}/data/parsers/fst/Turbine/Turbine.fst)
add_test(NAME cli.turbine_builtin COMMAND yawsweep turbine builtin)
set_tests_properties(cli.turbine_builtin PROPERTIES TIMEOUT 30 PASS_REGULAR_EXPRESSION
  "turbine yawsweep-5MW.*tip radius R +64 m.*gearbox ratio N +100 .*C_p\\* of the model +0\\.4[0-9]* ")
add_test(NAME cli.turbine_fst COMMAND yawsweep turbine ${YS_FST_DECK})
set_tests_properties(cli.turbine_fst PROPERTIES TIMEOUT 30 PASS_REGULAR_EXPRESSION
  "discon +[^\n]*ServoData/DISCON\\.IN \\(named at [^\n]*Turbine_ServoDyn\\.dat:22: DLL_InFile\\).*air density +1\\.2 kg/m\\^3 +[^\n]*Turbine\\.fst:29: AirDens.*K_0 \\(low-speed shaft\\) +210000 [^\n]*DISCON\\.IN:28: VS_Rgn2K")
add_test(NAME cli.turbine_fst_json COMMAND yawsweep turbine ${YS_FST_DECK} --format json)
set_tests_properties(cli.turbine_fst_json PROPERTIES TIMEOUT 30 PASS_REGULAR_EXPRESSION
  "\"turbine\": \"Turbine\".*\"files\": \\{\"fst\": .*\\{\"key\": \"air_density\", \"label\": \"air density\", \"value\": 1\\.2, \"unit\": \"kg/m\\^3\", \"from\": \"[^\"]*Turbine\\.fst:29: AirDens\"\\}")
ys_add_cli_fail_test(turbine_not_a_discon
  "not_a_controller\\.txt: holds none of the DISCON keys.*not a ROSCO DISCON\\.IN file \\(named at [^ ]*not_a_discon\\.yaml:6: discon\\)"
  turbine ${YS_CLI_DATA}/not_a_discon.yaml)
ys_add_cli_fail_test(turbine_no_file "give one FILE" turbine)
# windIO ontologies (tests/data/parsers/windio: the deck's turbine in v1 and v2).
set(YS_WINDIO ${CMAKE_CURRENT_SOURCE_DIR}/data/parsers/windio)
add_test(NAME cli.turbine_windio_v1 COMMAND yawsweep turbine ${YS_WINDIO}/turbine_v1.yaml)
set_tests_properties(cli.turbine_windio_v1 PROPERTIES TIMEOUT 30 PASS_REGULAR_EXPRESSION
  "windio +[^\n]*turbine_v1\\.yaml\n.*tip radius R +40 m +[^\n]*components\\.hub\\.diameter / 2 \\+ components\\.blade\\.outer_shape_bem\\.reference_axis\\.z.*air density +1\\.2 kg/m\\^3 +[^\n]*turbine_v1\\.yaml:[0-9]+: environment\\.air_density.*precone +-2\\.5 deg +[^\n]*components\\.hub\\.cone_angle.*prebend \\(tip\\) +0 m +[^\n]*reference_axis\\.x \\(at the tip; --geometry full models it.*gearbox ratio N +50 .*K_0 \\(low-speed shaft\\) +[0-9.e+]+ [^\n]*no torque gain in windIO.*rated rotor speed +19\\.6716 rpm +[^\n]*control\\.torque\\.VS_maxspd")
add_test(NAME cli.turbine_windio_v2_json COMMAND yawsweep turbine ${YS_WINDIO}/with_density.yaml --format json)
set_tests_properties(cli.turbine_windio_v2_json PROPERTIES TIMEOUT 30 PASS_REGULAR_EXPRESSION
  "\"files\": \\{\"windio\": \"[^\"]*turbine_v2\\.yaml \\(named at [^\"]*with_density\\.yaml:3: windio\\)\"\\}.*\"label\": \"prebend \\(tip\\)\", \"value\": 0, \"unit\": \"m\", \"from\": \"[^\"]*turbine_v2\\.yaml:[0-9]+: components\\.blade\\.reference_axis\\.x \\(at the tip; --geometry full models it")
add_test(NAME cli.point_windio COMMAND yawsweep point --turbine ${YS_WINDIO}/turbine_v1.yaml --yaw 20)
set_tests_properties(cli.point_windio PROPERTIES TIMEOUT 60 PASS_REGULAR_EXPRESSION
  "# turbine turbine_v1;.*yaw \\+20 deg: P_r 0\\.[0-9]+ ")
ys_add_cli_fail_test(turbine_bad_windio
  "bad_windio\\.yaml:12: components\\.blade\\.outer_shape_bem\\.chord\\.values: 3 values, grid has 4"
  turbine ${YS_CLI_DATA}/bad_windio.yaml)
