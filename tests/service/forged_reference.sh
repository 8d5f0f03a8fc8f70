# forged_reference.sh: a forger posing as the coordinator (ys_hostile
# --forge-references) publishes every assignment that carries no reference
# (the pairs' first yaw runs) again, same key and sequence number, with a
# made-up aligned reference, for 4 s. The workers compute with it and say
# so (Result.reference_given); the coordinator, which sent no reference with
# those assignments, rejects every such answer ("computed with a reference
# the assignment did not carry"), takes the items back after the item
# timeout, and the workers, given the item again without a reference, solve
# the pair's own (an earlier assignment's reference is forgotten). The table
# is the same bits as a clean computation.
# ctest-timeout: 90
. "$(dirname "$0")/common.sh"
: "${YS_HOSTILE:?}"
local_table "$YS_DATA/small.yaml" local.nc

start w1 "$YS_EXE" worker $DDS --id honest-1 --item-delay 0.3
start w2 "$YS_EXE" worker $DDS --id honest-2 --item-delay 0.3
"$YS_EXE" status $DDS --workers 2 --wait 20 >status0.log 2>&1 || fail "the workers did not join"
start forger "$YS_HOSTILE" --forge-references --domain "$YS_DOMAIN" --dds-config "$YS_DDS_CONFIG" \
  --dds-tag "$TAG" --job small --timeout 4
FORGER=$LAST_PID
start coord "$YS_EXE" coordinator "$YS_DATA/small.yaml" --output forged.nc --no-progress \
  --item-timeout 2 --yaws-per-item 2 $DDS
COORD=$LAST_PID
wait_exit $FORGER 30
[ "$EXIT_CODE" -eq 0 ] || fail "the forger forged nothing (exit $EXIT_CODE)"
wait_exit $COORD 60
[ "$EXIT_CODE" -eq 0 ] || fail "coordinator exited $EXIT_CODE"
cat forger.log
cat coord.log
same_table local.nc forged.nc
expect_line coord.log "job small: rejected [0-9]+ results?: computed with a reference the assignment did not carry\$"
N=$(sed -n 's/.*job small: rejected \([0-9]*\) results\{0,1\}: computed with a reference the assignment did not carry$/\1/p' coord.log)
echo "forged answers rejected: $N"
echo "ok"
