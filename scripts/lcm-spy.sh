#!/usr/bin/env bash
# lcm-spy with dexplore's message types decoded: builds the jar (scripts/lcm-java.sh)
# and starts the real lcm-spy binary with it on CLASSPATH. Needs Java and a
# display (headless: xvfb-run scripts/lcm-spy.sh). Extra arguments go to lcm-spy.
# usage: LCM_URL='udpm://239.255.76.67:7667?ttl=0' scripts/lcm-spy.sh
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
py=${PYTHON:-python3}
site=$("$py" -c 'import lcm, os; print(os.path.dirname(os.path.dirname(lcm.__file__)))')
jar=$("$here/lcm-java.sh")
export CLASSPATH="$jar${CLASSPATH:+:$CLASSPATH}"
exec "$site/bin/lcm-spy" --lcm-url="${LCM_URL:-udpm://239.255.76.67:7667?ttl=0}" "$@"
