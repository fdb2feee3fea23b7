-- penmime motion-set database, schema version 1 -> 2: the skinned mesh.
-- Applied after schema.sql, to new files as to older ones (DESIGN §4: newer
-- code migrates older files forward).

-- The figure's mesh for the editor's preview (DESIGN §3, §9), from the first
-- glTF file with a skin added to the set, normalised like its clips. At most
-- one row. BLOBs are little-endian: `positions` and `normals` 3 float32 per
-- vertex, `joints` 4 uint16 per vertex (joint.idx), `weights` 4 float32 per
-- vertex summing to 1, `indices` 3 uint32 per triangle, `inverse_binds` 16
-- float32 (column-major) per joint of the skeleton. A vertex's world position
-- is the weighted sum of world(joint) * inverse_bind(joint) * position.
CREATE TABLE mesh (
  id            INTEGER PRIMARY KEY CHECK (id = 1),
  source_path   TEXT NOT NULL,
  content_hash  TEXT NOT NULL,          -- FNV-1a 64 of the source file, hex
  vertex_count  INTEGER NOT NULL CHECK (vertex_count > 0),
  index_count   INTEGER NOT NULL CHECK (index_count > 0 AND index_count % 3 = 0),
  positions     BLOB NOT NULL,
  normals       BLOB NOT NULL,
  joints        BLOB NOT NULL,
  weights       BLOB NOT NULL,
  indices       BLOB NOT NULL,
  inverse_binds BLOB NOT NULL
) STRICT;
