//! Named groups as bits of the per-atom mask, as LAMMPS does (at most 32 groups, `all` is bit 0).

use crate::error::{Error, Result};

#[derive(Clone, Debug)]
pub struct Groups {
    names: Vec<Option<String>>,
}

impl Default for Groups {
    fn default() -> Self {
        let mut names = vec![None; 32];
        names[0] = Some("all".to_string());
        Groups { names }
    }
}

impl Groups {
    /// The bit of an existing group.
    pub fn bit(&self, name: &str) -> Option<u32> {
        self.names
            .iter()
            .position(|n| n.as_deref() == Some(name))
            .map(|k| 1u32 << k)
    }
    /// The bit of a group, creating it if needed.
    pub fn find_or_create(&mut self, name: &str) -> Result<u32> {
        if let Some(b) = self.bit(name) {
            return Ok(b);
        }
        let k = self
            .names
            .iter()
            .position(|n| n.is_none())
            .ok_or_else(|| Error::new("too many groups (LAMMPS allows 32)"))?;
        self.names[k] = Some(name.to_string());
        Ok(1u32 << k)
    }
    pub fn delete(&mut self, name: &str) -> Option<u32> {
        let k = self.names.iter().position(|n| n.as_deref() == Some(name))?;
        self.names[k] = None;
        Some(1u32 << k)
    }
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.names.iter().filter_map(|n| n.as_deref())
    }
}
