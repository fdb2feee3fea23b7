-- penmime motion-set database, schema version 2 -> 3: borrowed examples.
-- Applied after migration_2_mesh.sql, to new files as to older ones.

-- A clip retargeted from another set onto this set's skeleton (`penmime set
-- borrow`, DESIGN §4): its examples, contacts, keyframes and parameters are
-- this set's own rows, computed on the retargeted clip. Deleting the clip
-- (`penmime set unborrow`) deletes them all. The clip keeps the source clip's
-- name and content hash, so borrowing the same module again changes nothing.
CREATE TABLE borrowed (
  clip_id     INTEGER PRIMARY KEY REFERENCES clip(id) ON DELETE CASCADE,
  module      TEXT NOT NULL CHECK (module IN ('locomotion', 'standing', 'jump', 'standing_jump',
               'turn_left', 'turn_right', 'step_left', 'step_right', 'step_back')),
  source_set  TEXT NOT NULL,   -- the set's file, as given
  source_name TEXT NOT NULL,   -- that set's name
  source_clip TEXT NOT NULL,   -- the clip's name there
  leg_ratio   REAL NOT NULL CHECK (leg_ratio > 0),  -- this set's leg length / the source's
  joint_map   TEXT NOT NULL    -- JSON {"source": roles, "target": roles}, as `inspect --roles`
) STRICT;
