#!/usr/bin/env bash
# Build the Java classes of dexplore's LCM types (lcm-gen --java + javac) into
# one jar, for lcm-spy and lcm-logplayer-gui. Needs a JDK (Debian:
# openjdk-17-jdk-headless) and the lcm wheel (its lcm.jar). Prints the jar path.
# usage: scripts/lcm-java.sh [OUT_DIR]   (default build/lcm-java)
# (The CMake option -DDEXPLORE_BUILD_JAVA=ON builds the same jar in the build tree.)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/build/lcm-java}
py=${PYTHON:-python3}
site=$("$py" -c 'import lcm, os; print(os.path.dirname(os.path.dirname(lcm.__file__)))')
lcm_jar="$site/share/java/lcm.jar"
command -v javac >/dev/null || { echo "lcm-java: javac not found; install a JDK (e.g. openjdk-17-jdk-headless)" >&2; exit 1; }
[ -f "$lcm_jar" ] || { echo "lcm-java: $lcm_jar not found; install the lcm wheel (pip install lcm==1.5.3)" >&2; exit 1; }
rm -rf "$out/src" "$out/classes"
mkdir -p "$out/src" "$out/classes"
"$site/bin/lcm-gen" --java --jpath "$out/src" "$root"/lcm_types/*.lcm >/dev/null
javac -nowarn -cp "$lcm_jar" -d "$out/classes" "$out"/src/dexplore_msgs/*.java
jar cf "$out/dexplore_msgs.jar" -C "$out/classes" .
echo "$out/dexplore_msgs.jar"
