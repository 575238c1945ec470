#!/usr/bin/env bash
# The real PCL clouds: a folder of organized PCD files opens as one scene of views.
source "$(dirname "$0")/lib.sh"
expect_exit 0 "$CLI" info "$SHARED/data/pcl" --json
expect_in "$WORK/out" '"format": "pcd'
expect_in "$WORK/out" '"scenes": 1'
echo "e2e pcd folder: ok"
