# Flattens a JSON document written one value per line (nlohmann::json::dump(2), as dvrcompare writes
# render.json, report.json and probe.json) into "path=value" lines, one per scalar:
#   image_metrics.channels.r.mse_255=25.03   layers.3.name=threshold1_cells   a.image_size.0=256
# Object keys and array indices are joined by dots; strings lose their quotes (escapes are kept as
# written). Usage: awk -f tools/json_flat.awk report.json | grep '^image_metrics\.'
function path_of(leaf,    p, i) {
    p = ""
    for (i = 1; i <= depth; ++i) p = p (p == "" ? "" : ".") name[i]
    if (leaf != "") p = p (p == "" ? "" : ".") leaf
    return p
}
function unquote(v) {
    sub(/,$/, "", v)
    if (v ~ /^".*"$/) v = substr(v, 2, length(v) - 2)
    return v
}
# The key an element gets inside its parent: the object key given, or the array's next index.
function element_key(key) {
    if (depth > 0 && is_array[depth]) return next_index[depth]++
    return key
}
function open_container(key, array) {
    key = element_key(key)
    if (root_seen) { ++depth; name[depth] = key } else root_seen = 1
    is_array[depth] = array
    next_index[depth] = 0
}
{
    line = $0
    sub(/^[ \t]+/, "", line)
    sub(/[ \t\r]+$/, "", line)
    if (line == "") next
    key = ""
    if (match(line, /^"[^"]*": /)) {
        key = substr(line, 2, RLENGTH - 4)
        line = substr(line, RLENGTH + 1)
    }
    if (line == "{") { open_container(key, 0); next }
    if (line == "[") { open_container(key, 1); next }
    if (line ~ /^[}\]],?$/) { if (depth > 0) --depth; next }
    if (line ~ /^(\{\}|\[\]),?$/) { element_key(key); next }
    print path_of(element_key(key)) "=" unquote(line)
}
