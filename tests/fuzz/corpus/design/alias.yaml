name: &n alias
geometry: {projectile_radius_mm: 4, bore_radius_mm: *n}
