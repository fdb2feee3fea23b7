-- penmime motion-set database, schema version 3 -> 4: the edit history.
-- Applied after migration_3_borrowed.sql, to new files as to older ones.

-- Every edit of the set through the pipeline's set-edit functions, from the
-- editor or from `penmime set` (DESIGN §4), is one step of this table, made
-- in the edit's own transaction: undo and redo (set_history.h) take the set
-- back and forth along it, and the history outlives the process that made it.
-- At most one step is 'recording': the edit under way, whose changed rows the
-- triggers below write down. Steps are 'done' (in the set) or 'undone' (taken
-- back, ready to redo); a new step discards the undone ones. Ids are never
-- reused, so a step's id names the state it leads to.
CREATE TABLE history (
  id    INTEGER PRIMARY KEY AUTOINCREMENT,
  name  TEXT NOT NULL,                -- what the edit did: "delete walk_slow"
  state TEXT NOT NULL CHECK (state IN ('recording', 'done', 'undone'))
) STRICT;
CREATE UNIQUE INDEX history_one_recording ON history(state) WHERE state = 'recording';

-- What a step changed, one row a changed row of a table, in the order they
-- changed. `op` is what happened to the row; its values are what it takes to
-- change it back: the key of an inserted row, the whole of a deleted one,
-- and the whole of an updated one as it was, then its key as it is now.
-- Replaying a step's changes backwards makes the changes of the way back.
CREATE TABLE history_change (
  id      INTEGER PRIMARY KEY,
  step_id INTEGER NOT NULL REFERENCES history(id) ON DELETE CASCADE,
  tbl     TEXT NOT NULL,
  op      TEXT NOT NULL CHECK (op IN ('insert', 'delete', 'update'))
) STRICT;
CREATE INDEX history_change_step ON history_change(step_id);

-- The values of a change by column: `col` is the column's position in its
-- table (pragma table_info's cid); an update's current key follows at the
-- table's column count plus the key column's position in the key.
CREATE TABLE history_value (
  change_id INTEGER NOT NULL REFERENCES history_change(id) ON DELETE CASCADE,
  col       INTEGER NOT NULL CHECK (col >= 0),
  value     ANY,
  PRIMARY KEY (change_id, col)
) STRICT;

-- One trigger per table and kind of change, all alike: while a step
-- records, the change and its values.

CREATE TRIGGER history_joint_insert AFTER INSERT ON joint WHEN EXISTS (SELECT 1 FROM history WHERE state = 'recording')
BEGIN
  INSERT INTO history_change (step_id, tbl, op)
    SELECT id, 'joint', 'insert' FROM history WHERE state = 'recording';
  INSERT INTO history_value (change_id, col, value) VALUES
    ((SELECT max(id) FROM history_change), 0, NEW.idx);
END;
CREATE TRIGGER history_joint_delete AFTER DELETE ON joint WHEN EXISTS (SELECT 1 FROM history WHERE state = 'recording')
BEGIN
  INSERT INTO history_change (step_id, tbl, op)
    SELECT id, 'joint', 'delete' FROM history WHERE state = 'recording';
  INSERT INTO history_value (change_id, col, value) VALUES
    ((SELECT max(id) FROM history_change), 0, OLD.idx),
    ((SELECT max(id) FROM history_change), 1, OLD.name),
    ((SELECT max(id) FROM history_change), 2, OLD.parent),
    ((SELECT max(id) FROM history_change), 3, OLD.offset_x),
    ((SELECT max(id) FROM history_change), 4, OLD.offset_y),
    ((SELECT max(id) FROM history_change), 5, OLD.offset_z);
END;
CREATE TRIGGER history_joint_update AFTER UPDATE ON joint
  WHEN EXISTS (SELECT 1 FROM history WHERE state = 'recording')
  AND (OLD.idx IS NOT NEW.idx OR OLD.name IS NOT NEW.name OR OLD.parent IS NOT NEW.parent OR OLD.offset_x IS NOT NEW.offset_x OR OLD.offset_y IS NOT NEW.offset_y OR OLD.offset_z IS NOT NEW.offset_z)
BEGIN
  INSERT INTO history_change (step_id, tbl, op)
    SELECT id, 'joint', 'update' FROM history WHERE state = 'recording';
  INSERT INTO history_value (change_id, col, value) VALUES
    ((SELECT max(id) FROM history_change), 0, OLD.idx),
    ((SELECT max(id) FROM history_change), 1, OLD.name),
    ((SELECT max(id) FROM history_change), 2, OLD.parent),
    ((SELECT max(id) FROM history_change), 3, OLD.offset_x),
    ((SELECT max(id) FROM history_change), 4, OLD.offset_y),
    ((SELECT max(id) FROM history_change), 5, OLD.offset_z),
    ((SELECT max(id) FROM history_change), 6, NEW.idx);
END;

CREATE TRIGGER history_clip_insert AFTER INSERT ON clip WHEN EXISTS (SELECT 1 FROM history WHERE state = 'recording')
BEGIN
  INSERT INTO history_change (step_id, tbl, op)
    SELECT id, 'clip', 'insert' FROM history WHERE state = 'recording';
  INSERT INTO history_value (change_id, col, value) VALUES
    ((SELECT max(id) FROM history_change), 0, NEW.id);
END;
CREATE TRIGGER history_clip_delete AFTER DELETE ON clip WHEN EXISTS (SELECT 1 FROM history WHERE state = 'recording')
BEGIN
  INSERT INTO history_change (step_id, tbl, op)
    SELECT id, 'clip', 'delete' FROM history WHERE state = 'recording';
  INSERT INTO history_value (change_id, col, value) VALUES
    ((SELECT max(id) FROM history_change), 0, OLD.id),
    ((SELECT max(id) FROM history_change), 1, OLD.name),
    ((SELECT max(id) FROM history_change), 2, OLD.source_path),
    ((SELECT max(id) FROM history_change), 3, OLD.content_hash),
    ((SELECT max(id) FROM history_change), 4, OLD.frame_time),
    ((SELECT max(id) FROM history_change), 5, OLD.frame_count),
    ((SELECT max(id) FROM history_change), 6, OLD.frames),
    ((SELECT max(id) FROM history_change), 7, OLD.scales),
    ((SELECT max(id) FROM history_change), 8, OLD.world_frame);
END;
CREATE TRIGGER history_clip_update AFTER UPDATE ON clip
  WHEN EXISTS (SELECT 1 FROM history WHERE state = 'recording')
  AND (OLD.id IS NOT NEW.id OR OLD.name IS NOT NEW.name OR OLD.source_path IS NOT NEW.source_path OR OLD.content_hash IS NOT NEW.content_hash OR OLD.frame_time IS NOT NEW.frame_time OR OLD.frame_count IS NOT NEW.frame_count OR OLD.frames IS NOT NEW.frames OR OLD.scales IS NOT NEW.scales OR OLD.world_frame IS NOT NEW.world_frame)
BEGIN
  INSERT INTO history_change (step_id, tbl, op)
    SELECT id, 'clip', 'update' FROM history WHERE state = 'recording';
  INSERT INTO history_value (change_id, col, value) VALUES
    ((SELECT max(id) FROM history_change), 0, OLD.id),
    ((SELECT max(id) FROM history_change), 1, OLD.name),
    ((SELECT max(id) FROM history_change), 2, OLD.source_path),
    ((SELECT max(id) FROM history_change), 3, OLD.content_hash),
    ((SELECT max(id) FROM history_change), 4, OLD.frame_time),
    ((SELECT max(id) FROM history_change), 5, OLD.frame_count),
    ((SELECT max(id) FROM history_change), 6, OLD.frames),
    ((SELECT max(id) FROM history_change), 7, OLD.scales),
    ((SELECT max(id) FROM history_change), 8, OLD.world_frame),
    ((SELECT max(id) FROM history_change), 9, NEW.id);
END;

CREATE TRIGGER history_contact_insert AFTER INSERT ON contact WHEN EXISTS (SELECT 1 FROM history WHERE state = 'recording')
BEGIN
  INSERT INTO history_change (step_id, tbl, op)
    SELECT id, 'contact', 'insert' FROM history WHERE state = 'recording';
  INSERT INTO history_value (change_id, col, value) VALUES
    ((SELECT max(id) FROM history_change), 0, NEW.clip_id),
    ((SELECT max(id) FROM history_change), 1, NEW.foot),
    ((SELECT max(id) FROM history_change), 2, NEW.first_frame);
END;
CREATE TRIGGER history_contact_delete AFTER DELETE ON contact WHEN EXISTS (SELECT 1 FROM history WHERE state = 'recording')
BEGIN
  INSERT INTO history_change (step_id, tbl, op)
    SELECT id, 'contact', 'delete' FROM history WHERE state = 'recording';
  INSERT INTO history_value (change_id, col, value) VALUES
    ((SELECT max(id) FROM history_change), 0, OLD.clip_id),
    ((SELECT max(id) FROM history_change), 1, OLD.foot),
    ((SELECT max(id) FROM history_change), 2, OLD.first_frame),
    ((SELECT max(id) FROM history_change), 3, OLD.last_frame);
END;
CREATE TRIGGER history_contact_update AFTER UPDATE ON contact
  WHEN EXISTS (SELECT 1 FROM history WHERE state = 'recording')
  AND (OLD.clip_id IS NOT NEW.clip_id OR OLD.foot IS NOT NEW.foot OR OLD.first_frame IS NOT NEW.first_frame OR OLD.last_frame IS NOT NEW.last_frame)
BEGIN
  INSERT INTO history_change (step_id, tbl, op)
    SELECT id, 'contact', 'update' FROM history WHERE state = 'recording';
  INSERT INTO history_value (change_id, col, value) VALUES
    ((SELECT max(id) FROM history_change), 0, OLD.clip_id),
    ((SELECT max(id) FROM history_change), 1, OLD.foot),
    ((SELECT max(id) FROM history_change), 2, OLD.first_frame),
    ((SELECT max(id) FROM history_change), 3, OLD.last_frame),
    ((SELECT max(id) FROM history_change), 4, NEW.clip_id),
    ((SELECT max(id) FROM history_change), 5, NEW.foot),
    ((SELECT max(id) FROM history_change), 6, NEW.first_frame);
END;

CREATE TRIGGER history_module_insert AFTER INSERT ON module WHEN EXISTS (SELECT 1 FROM history WHERE state = 'recording')
BEGIN
  INSERT INTO history_change (step_id, tbl, op)
    SELECT id, 'module', 'insert' FROM history WHERE state = 'recording';
  INSERT INTO history_value (change_id, col, value) VALUES
    ((SELECT max(id) FROM history_change), 0, NEW.id);
END;
CREATE TRIGGER history_module_delete AFTER DELETE ON module WHEN EXISTS (SELECT 1 FROM history WHERE state = 'recording')
BEGIN
  INSERT INTO history_change (step_id, tbl, op)
    SELECT id, 'module', 'delete' FROM history WHERE state = 'recording';
  INSERT INTO history_value (change_id, col, value) VALUES
    ((SELECT max(id) FROM history_change), 0, OLD.id),
    ((SELECT max(id) FROM history_change), 1, OLD.kind);
END;
CREATE TRIGGER history_module_update AFTER UPDATE ON module
  WHEN EXISTS (SELECT 1 FROM history WHERE state = 'recording')
  AND (OLD.id IS NOT NEW.id OR OLD.kind IS NOT NEW.kind)
BEGIN
  INSERT INTO history_change (step_id, tbl, op)
    SELECT id, 'module', 'update' FROM history WHERE state = 'recording';
  INSERT INTO history_value (change_id, col, value) VALUES
    ((SELECT max(id) FROM history_change), 0, OLD.id),
    ((SELECT max(id) FROM history_change), 1, OLD.kind),
    ((SELECT max(id) FROM history_change), 2, NEW.id);
END;

CREATE TRIGGER history_example_insert AFTER INSERT ON example WHEN EXISTS (SELECT 1 FROM history WHERE state = 'recording')
BEGIN
  INSERT INTO history_change (step_id, tbl, op)
    SELECT id, 'example', 'insert' FROM history WHERE state = 'recording';
  INSERT INTO history_value (change_id, col, value) VALUES
    ((SELECT max(id) FROM history_change), 0, NEW.id);
END;
CREATE TRIGGER history_example_delete AFTER DELETE ON example WHEN EXISTS (SELECT 1 FROM history WHERE state = 'recording')
BEGIN
  INSERT INTO history_change (step_id, tbl, op)
    SELECT id, 'example', 'delete' FROM history WHERE state = 'recording';
  INSERT INTO history_value (change_id, col, value) VALUES
    ((SELECT max(id) FROM history_change), 0, OLD.id),
    ((SELECT max(id) FROM history_change), 1, OLD.name),
    ((SELECT max(id) FROM history_change), 2, OLD.module_id),
    ((SELECT max(id) FROM history_change), 3, OLD.clip_id),
    ((SELECT max(id) FROM history_change), 4, OLD.first_frame),
    ((SELECT max(id) FROM history_change), 5, OLD.last_frame),
    ((SELECT max(id) FROM history_change), 6, OLD.mirrored);
END;
CREATE TRIGGER history_example_update AFTER UPDATE ON example
  WHEN EXISTS (SELECT 1 FROM history WHERE state = 'recording')
  AND (OLD.id IS NOT NEW.id OR OLD.name IS NOT NEW.name OR OLD.module_id IS NOT NEW.module_id OR OLD.clip_id IS NOT NEW.clip_id OR OLD.first_frame IS NOT NEW.first_frame OR OLD.last_frame IS NOT NEW.last_frame OR OLD.mirrored IS NOT NEW.mirrored)
BEGIN
  INSERT INTO history_change (step_id, tbl, op)
    SELECT id, 'example', 'update' FROM history WHERE state = 'recording';
  INSERT INTO history_value (change_id, col, value) VALUES
    ((SELECT max(id) FROM history_change), 0, OLD.id),
    ((SELECT max(id) FROM history_change), 1, OLD.name),
    ((SELECT max(id) FROM history_change), 2, OLD.module_id),
    ((SELECT max(id) FROM history_change), 3, OLD.clip_id),
    ((SELECT max(id) FROM history_change), 4, OLD.first_frame),
    ((SELECT max(id) FROM history_change), 5, OLD.last_frame),
    ((SELECT max(id) FROM history_change), 6, OLD.mirrored),
    ((SELECT max(id) FROM history_change), 7, NEW.id);
END;

CREATE TRIGGER history_keyframe_insert AFTER INSERT ON keyframe WHEN EXISTS (SELECT 1 FROM history WHERE state = 'recording')
BEGIN
  INSERT INTO history_change (step_id, tbl, op)
    SELECT id, 'keyframe', 'insert' FROM history WHERE state = 'recording';
  INSERT INTO history_value (change_id, col, value) VALUES
    ((SELECT max(id) FROM history_change), 0, NEW.example_id),
    ((SELECT max(id) FROM history_change), 1, NEW.idx);
END;
CREATE TRIGGER history_keyframe_delete AFTER DELETE ON keyframe WHEN EXISTS (SELECT 1 FROM history WHERE state = 'recording')
BEGIN
  INSERT INTO history_change (step_id, tbl, op)
    SELECT id, 'keyframe', 'delete' FROM history WHERE state = 'recording';
  INSERT INTO history_value (change_id, col, value) VALUES
    ((SELECT max(id) FROM history_change), 0, OLD.example_id),
    ((SELECT max(id) FROM history_change), 1, OLD.idx),
    ((SELECT max(id) FROM history_change), 2, OLD.frame),
    ((SELECT max(id) FROM history_change), 3, OLD.kind);
END;
CREATE TRIGGER history_keyframe_update AFTER UPDATE ON keyframe
  WHEN EXISTS (SELECT 1 FROM history WHERE state = 'recording')
  AND (OLD.example_id IS NOT NEW.example_id OR OLD.idx IS NOT NEW.idx OR OLD.frame IS NOT NEW.frame OR OLD.kind IS NOT NEW.kind)
BEGIN
  INSERT INTO history_change (step_id, tbl, op)
    SELECT id, 'keyframe', 'update' FROM history WHERE state = 'recording';
  INSERT INTO history_value (change_id, col, value) VALUES
    ((SELECT max(id) FROM history_change), 0, OLD.example_id),
    ((SELECT max(id) FROM history_change), 1, OLD.idx),
    ((SELECT max(id) FROM history_change), 2, OLD.frame),
    ((SELECT max(id) FROM history_change), 3, OLD.kind),
    ((SELECT max(id) FROM history_change), 4, NEW.example_id),
    ((SELECT max(id) FROM history_change), 5, NEW.idx);
END;

CREATE TRIGGER history_parameter_insert AFTER INSERT ON parameter WHEN EXISTS (SELECT 1 FROM history WHERE state = 'recording')
BEGIN
  INSERT INTO history_change (step_id, tbl, op)
    SELECT id, 'parameter', 'insert' FROM history WHERE state = 'recording';
  INSERT INTO history_value (change_id, col, value) VALUES
    ((SELECT max(id) FROM history_change), 0, NEW.example_id),
    ((SELECT max(id) FROM history_change), 1, NEW.name);
END;
CREATE TRIGGER history_parameter_delete AFTER DELETE ON parameter WHEN EXISTS (SELECT 1 FROM history WHERE state = 'recording')
BEGIN
  INSERT INTO history_change (step_id, tbl, op)
    SELECT id, 'parameter', 'delete' FROM history WHERE state = 'recording';
  INSERT INTO history_value (change_id, col, value) VALUES
    ((SELECT max(id) FROM history_change), 0, OLD.example_id),
    ((SELECT max(id) FROM history_change), 1, OLD.name),
    ((SELECT max(id) FROM history_change), 2, OLD.value),
    ((SELECT max(id) FROM history_change), 3, OLD.source);
END;
CREATE TRIGGER history_parameter_update AFTER UPDATE ON parameter
  WHEN EXISTS (SELECT 1 FROM history WHERE state = 'recording')
  AND (OLD.example_id IS NOT NEW.example_id OR OLD.name IS NOT NEW.name OR OLD.value IS NOT NEW.value OR OLD.source IS NOT NEW.source)
BEGIN
  INSERT INTO history_change (step_id, tbl, op)
    SELECT id, 'parameter', 'update' FROM history WHERE state = 'recording';
  INSERT INTO history_value (change_id, col, value) VALUES
    ((SELECT max(id) FROM history_change), 0, OLD.example_id),
    ((SELECT max(id) FROM history_change), 1, OLD.name),
    ((SELECT max(id) FROM history_change), 2, OLD.value),
    ((SELECT max(id) FROM history_change), 3, OLD.source),
    ((SELECT max(id) FROM history_change), 4, NEW.example_id),
    ((SELECT max(id) FROM history_change), 5, NEW.name);
END;

CREATE TRIGGER history_config_insert AFTER INSERT ON config WHEN EXISTS (SELECT 1 FROM history WHERE state = 'recording')
BEGIN
  INSERT INTO history_change (step_id, tbl, op)
    SELECT id, 'config', 'insert' FROM history WHERE state = 'recording';
  INSERT INTO history_value (change_id, col, value) VALUES
    ((SELECT max(id) FROM history_change), 0, NEW.key);
END;
CREATE TRIGGER history_config_delete AFTER DELETE ON config WHEN EXISTS (SELECT 1 FROM history WHERE state = 'recording')
BEGIN
  INSERT INTO history_change (step_id, tbl, op)
    SELECT id, 'config', 'delete' FROM history WHERE state = 'recording';
  INSERT INTO history_value (change_id, col, value) VALUES
    ((SELECT max(id) FROM history_change), 0, OLD.key),
    ((SELECT max(id) FROM history_change), 1, OLD.value);
END;
CREATE TRIGGER history_config_update AFTER UPDATE ON config
  WHEN EXISTS (SELECT 1 FROM history WHERE state = 'recording')
  AND (OLD.key IS NOT NEW.key OR OLD.value IS NOT NEW.value)
BEGIN
  INSERT INTO history_change (step_id, tbl, op)
    SELECT id, 'config', 'update' FROM history WHERE state = 'recording';
  INSERT INTO history_value (change_id, col, value) VALUES
    ((SELECT max(id) FROM history_change), 0, OLD.key),
    ((SELECT max(id) FROM history_change), 1, OLD.value),
    ((SELECT max(id) FROM history_change), 2, NEW.key);
END;

CREATE TRIGGER history_mesh_insert AFTER INSERT ON mesh WHEN EXISTS (SELECT 1 FROM history WHERE state = 'recording')
BEGIN
  INSERT INTO history_change (step_id, tbl, op)
    SELECT id, 'mesh', 'insert' FROM history WHERE state = 'recording';
  INSERT INTO history_value (change_id, col, value) VALUES
    ((SELECT max(id) FROM history_change), 0, NEW.id);
END;
CREATE TRIGGER history_mesh_delete AFTER DELETE ON mesh WHEN EXISTS (SELECT 1 FROM history WHERE state = 'recording')
BEGIN
  INSERT INTO history_change (step_id, tbl, op)
    SELECT id, 'mesh', 'delete' FROM history WHERE state = 'recording';
  INSERT INTO history_value (change_id, col, value) VALUES
    ((SELECT max(id) FROM history_change), 0, OLD.id),
    ((SELECT max(id) FROM history_change), 1, OLD.source_path),
    ((SELECT max(id) FROM history_change), 2, OLD.content_hash),
    ((SELECT max(id) FROM history_change), 3, OLD.vertex_count),
    ((SELECT max(id) FROM history_change), 4, OLD.index_count),
    ((SELECT max(id) FROM history_change), 5, OLD.positions),
    ((SELECT max(id) FROM history_change), 6, OLD.normals),
    ((SELECT max(id) FROM history_change), 7, OLD.joints),
    ((SELECT max(id) FROM history_change), 8, OLD.weights),
    ((SELECT max(id) FROM history_change), 9, OLD.indices),
    ((SELECT max(id) FROM history_change), 10, OLD.inverse_binds);
END;
CREATE TRIGGER history_mesh_update AFTER UPDATE ON mesh
  WHEN EXISTS (SELECT 1 FROM history WHERE state = 'recording')
  AND (OLD.id IS NOT NEW.id OR OLD.source_path IS NOT NEW.source_path OR OLD.content_hash IS NOT NEW.content_hash OR OLD.vertex_count IS NOT NEW.vertex_count OR OLD.index_count IS NOT NEW.index_count OR OLD.positions IS NOT NEW.positions OR OLD.normals IS NOT NEW.normals OR OLD.joints IS NOT NEW.joints OR OLD.weights IS NOT NEW.weights OR OLD.indices IS NOT NEW.indices OR OLD.inverse_binds IS NOT NEW.inverse_binds)
BEGIN
  INSERT INTO history_change (step_id, tbl, op)
    SELECT id, 'mesh', 'update' FROM history WHERE state = 'recording';
  INSERT INTO history_value (change_id, col, value) VALUES
    ((SELECT max(id) FROM history_change), 0, OLD.id),
    ((SELECT max(id) FROM history_change), 1, OLD.source_path),
    ((SELECT max(id) FROM history_change), 2, OLD.content_hash),
    ((SELECT max(id) FROM history_change), 3, OLD.vertex_count),
    ((SELECT max(id) FROM history_change), 4, OLD.index_count),
    ((SELECT max(id) FROM history_change), 5, OLD.positions),
    ((SELECT max(id) FROM history_change), 6, OLD.normals),
    ((SELECT max(id) FROM history_change), 7, OLD.joints),
    ((SELECT max(id) FROM history_change), 8, OLD.weights),
    ((SELECT max(id) FROM history_change), 9, OLD.indices),
    ((SELECT max(id) FROM history_change), 10, OLD.inverse_binds),
    ((SELECT max(id) FROM history_change), 11, NEW.id);
END;

CREATE TRIGGER history_borrowed_insert AFTER INSERT ON borrowed WHEN EXISTS (SELECT 1 FROM history WHERE state = 'recording')
BEGIN
  INSERT INTO history_change (step_id, tbl, op)
    SELECT id, 'borrowed', 'insert' FROM history WHERE state = 'recording';
  INSERT INTO history_value (change_id, col, value) VALUES
    ((SELECT max(id) FROM history_change), 0, NEW.clip_id);
END;
CREATE TRIGGER history_borrowed_delete AFTER DELETE ON borrowed WHEN EXISTS (SELECT 1 FROM history WHERE state = 'recording')
BEGIN
  INSERT INTO history_change (step_id, tbl, op)
    SELECT id, 'borrowed', 'delete' FROM history WHERE state = 'recording';
  INSERT INTO history_value (change_id, col, value) VALUES
    ((SELECT max(id) FROM history_change), 0, OLD.clip_id),
    ((SELECT max(id) FROM history_change), 1, OLD.module),
    ((SELECT max(id) FROM history_change), 2, OLD.source_set),
    ((SELECT max(id) FROM history_change), 3, OLD.source_name),
    ((SELECT max(id) FROM history_change), 4, OLD.source_clip),
    ((SELECT max(id) FROM history_change), 5, OLD.leg_ratio),
    ((SELECT max(id) FROM history_change), 6, OLD.joint_map);
END;
CREATE TRIGGER history_borrowed_update AFTER UPDATE ON borrowed
  WHEN EXISTS (SELECT 1 FROM history WHERE state = 'recording')
  AND (OLD.clip_id IS NOT NEW.clip_id OR OLD.module IS NOT NEW.module OR OLD.source_set IS NOT NEW.source_set OR OLD.source_name IS NOT NEW.source_name OR OLD.source_clip IS NOT NEW.source_clip OR OLD.leg_ratio IS NOT NEW.leg_ratio OR OLD.joint_map IS NOT NEW.joint_map)
BEGIN
  INSERT INTO history_change (step_id, tbl, op)
    SELECT id, 'borrowed', 'update' FROM history WHERE state = 'recording';
  INSERT INTO history_value (change_id, col, value) VALUES
    ((SELECT max(id) FROM history_change), 0, OLD.clip_id),
    ((SELECT max(id) FROM history_change), 1, OLD.module),
    ((SELECT max(id) FROM history_change), 2, OLD.source_set),
    ((SELECT max(id) FROM history_change), 3, OLD.source_name),
    ((SELECT max(id) FROM history_change), 4, OLD.source_clip),
    ((SELECT max(id) FROM history_change), 5, OLD.leg_ratio),
    ((SELECT max(id) FROM history_change), 6, OLD.joint_map),
    ((SELECT max(id) FROM history_change), 7, NEW.clip_id);
END;
