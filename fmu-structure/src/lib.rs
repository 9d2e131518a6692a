//! The numerical substructure: the 3-story, 2-bay steel moment frame (MODEL.md section 1).
