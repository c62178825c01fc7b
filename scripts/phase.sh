# Sourced by the test and CI scripts: `phase NAME COMMAND...` runs COMMAND and says
# how long it took; when $M16IB_PHASES names a file, it also appends "NAME<TAB>SECONDS"
# there (".ci/run" prints them all at the end). A failing command is noted as failed
# and its exit code passed on.
phase() {
    local name=$1 t0=$SECONDS rc=0
    shift
    "$@" || rc=$?
    local dt=$((SECONDS - t0))
    [ "$rc" = 0 ] || name="$name (failed)"
    echo "== $name: ${dt} s" >&2
    if [ -n "${M16IB_PHASES:-}" ]; then
        printf '%s\t%s\n' "$name" "$dt" >>"$M16IB_PHASES"
    fi
    return "$rc"
}
