# Sourced by the benchmark scripts that own one block of docs/performance.md
# (latency.sh, bench-batch.sh, soak.sh); bench.sh keeps every such block
# when it rewrites the rest of the file.
#   doc_block_put NAME FILE < BLOCK   replaces the block NAME in FILE (or appends it);
#                                     BLOCK starts with <!-- NAME:begin ...--> and ends with <!-- NAME:end -->
#   doc_blocks FILE                   prints every block of FILE, each followed by a blank line
doc_block_put() {
  local name="$1" file="$2" block
  block=$(cat)
  mkdir -p "$(dirname "$file")"
  if [ -f "$file" ] && grep -q "<!-- $name:begin" "$file"; then
    awk -v block="$block" -v b="<!-- $name:begin" -v e="<!-- $name:end" '
      index($0, b) == 1 { print block; skip = 1; next }
      index($0, e) == 1 { skip = 0; next }
      !skip { print }' "$file" >"$file.tmp" && mv "$file.tmp" "$file"
  else
    printf '\n%s\n' "$block" >>"$file"
  fi
}
doc_blocks() {
  [ -f "$1" ] || return 0
  awk '/^<!-- [a-z]+:begin/ { on = 1 } on { print } /^<!-- [a-z]+:end -->/ { on = 0; print "" }' "$1"
}
