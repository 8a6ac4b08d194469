// Bullet rig comparison benchmark (being written).
