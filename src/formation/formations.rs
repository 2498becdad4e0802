//! Several formations in one scenario: which formation each vehicle ends
//! in, each formation's centre, and the types of vehicles and slots, all
//! checked together when a scenario is built.

use nalgebra::Vector3;

use crate::error::{Error, Result};

use super::assignment::{SlotAssignment, TypeGroup};

/// What the builder was given about formations, centres and types.
pub(super) struct Given<'a> {
    pub(super) slots: &'a [Vector3<f64>],
    /// Each vehicle's formation, from 0; empty for one formation.
    pub(super) formations: &'a [usize],
    /// Each formation's centre; one entry for one formation.
    pub(super) centres: &'a [usize],
    pub(super) vehicle_types: &'a [String],
    pub(super) slot_types: &'a [String],
    pub(super) assignment: SlotAssignment,
}

/// Where every vehicle's slot is measured from.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Plan {
    /// Each vehicle's formation, from 0.
    pub(crate) formation_of: Vec<usize>,
    /// Each formation's centre.
    pub(crate) centres: Vec<usize>,
    /// Each vehicle's centre: its formation's.
    pub(crate) centre_of: Vec<usize>,
    /// Under [`SlotAssignment::ByType`], the vehicles and slots of each
    /// formation and type, the centres left out; none otherwise.
    pub(crate) groups: Vec<TypeGroup>,
}

fn type_of(list: &[String], i: usize) -> &str {
    list.get(i).map_or("", String::as_str)
}

impl Given<'_> {
    /// The plan, after checking the formations (one per vehicle or none,
    /// numbered from 0 without gaps), the centres (one per formation, each
    /// in its own, each with a zero slot) and the types.
    pub(super) fn plan(&self) -> Result<Plan> {
        let n = self.slots.len();
        let formation_of: Vec<usize> = if self.formations.is_empty() {
            vec![0; n]
        } else if self.formations.len() != n {
            return Err(Error::setting(
                "formations",
                format!("{} entries for {n} vehicles", self.formations.len()),
                "one formation per vehicle",
            ));
        } else {
            self.formations.to_vec()
        };
        if let Some(i) = formation_of.iter().position(|&k| k >= n) {
            return Err(Error::setting(
                "formations",
                format!(
                    "vehicle {} in formation {}",
                    i + 1,
                    formation_of[i].saturating_add(1)
                ),
                "formations numbered from 0 (from 1 in files), at most one per vehicle",
            ));
        }
        let count = formation_of.iter().max().map_or(1, |m| m + 1);
        if let Some(k) = (0..count).find(|k| !formation_of.contains(k)) {
            return Err(Error::setting(
                "formations",
                format!("formation {} has no vehicle", k + 1),
                "formations numbered without gaps",
            ));
        }
        if self.centres.len() != count {
            return Err(Error::setting(
                "centres",
                format!("{} centres for {count} formations", self.centres.len()),
                "one centre per formation",
            ));
        }
        for (k, &c) in self.centres.iter().enumerate() {
            let name = if count == 1 { "centre" } else { "centres" };
            if c >= n {
                return Err(Error::setting(
                    name,
                    c,
                    "the index of one of the vehicles, from 0",
                ));
            }
            if formation_of[c] != k {
                return Err(Error::setting(
                    name,
                    format!(
                        "vehicle {} as the centre of formation {}, but it is in formation {}",
                        c + 1,
                        k + 1,
                        formation_of[c] + 1
                    ),
                    "each formation's centre one of its vehicles",
                ));
            }
            if self.slots[c] != Vector3::zeros() {
                return Err(Error::setting(
                    "centre slot",
                    format!("vehicle {}: {:?}", c + 1, self.slots[c].as_slice()),
                    "zero: slots are relative to the centre",
                ));
            }
        }
        let centre_of = formation_of.iter().map(|&k| self.centres[k]).collect();
        let groups = self.type_groups(&formation_of)?;
        Ok(Plan {
            formation_of,
            centres: self.centres.to_vec(),
            centre_of,
            groups,
        })
    }

    fn type_groups(&self, formation_of: &[usize]) -> Result<Vec<TypeGroup>> {
        let n = self.slots.len();
        let (vt, st) = (self.vehicle_types, self.slot_types);
        let typed = !vt.is_empty() || !st.is_empty();
        if typed {
            for (what, list) in [("vehicle_types", vt), ("slot_types", st)] {
                if list.len() != n {
                    let other = if list.is_empty() {
                        " (a scenario that types its vehicles types every slot, and the other way round)"
                    } else {
                        ""
                    };
                    return Err(Error::setting(
                        what,
                        format!("{} names for {n} vehicles{other}", list.len()),
                        "one type name per vehicle and per slot",
                    ));
                }
            }
            for (what, list) in [("vehicle", vt), ("slot", st)] {
                if let Some(i) = list.iter().position(|t| t.trim().is_empty()) {
                    return Err(Error::setting(
                        "type",
                        format!("{what} {}'s type {:?}", i + 1, list[i]),
                        "a non-empty name",
                    ));
                }
            }
            if let Some(j) = st.iter().position(|t| !vt.contains(t)) {
                return Err(Error::setting(
                    "type",
                    format!("slot {}'s type {:?}, which no vehicle has", j + 1, st[j]),
                    "the type of one of the vehicles",
                ));
            }
            let mut names: Vec<&String> = vt.iter().collect();
            names.sort();
            names.dedup();
            for name in names {
                let vehicles = vt.iter().filter(|t| *t == name).count();
                let slots = st.iter().filter(|t| *t == name).count();
                if vehicles != slots {
                    return Err(Error::setting(
                        "type",
                        format!("{name:?}: {vehicles} vehicles but {slots} slots"),
                        "as many slots of each type as vehicles",
                    ));
                }
            }
        }
        match self.assignment {
            SlotAssignment::Listed => {
                if let Some(i) = (0..n).find(|&i| type_of(vt, i) != type_of(st, i)) {
                    return Err(Error::setting(
                        "type",
                        format!(
                            "vehicle {} of type {:?} listed with a slot of type {:?}",
                            i + 1,
                            vt[i],
                            st[i]
                        ),
                        "each vehicle's listed slot of its own type (or SlotAssignment::ByType)",
                    ));
                }
                Ok(Vec::new())
            }
            SlotAssignment::ByType => {
                for &c in self.centres {
                    if type_of(vt, c) != type_of(st, c) {
                        return Err(Error::setting(
                            "type",
                            format!(
                                "the centre, vehicle {}, of type {:?} with a slot of type {:?}",
                                c + 1,
                                vt[c],
                                st[c]
                            ),
                            "the centre's own slot of its type: it keeps it, as the formation's origin",
                        ));
                    }
                }
                // Each formation's vehicles take its slots: the groups are
                // per formation and type, and each needs as many of both.
                let centre = |i: usize| self.centres.contains(&i);
                let mut groups: Vec<(usize, &str, TypeGroup)> = Vec::new();
                for i in (0..n).filter(|&i| !centre(i)) {
                    let (f, t) = (formation_of[i], type_of(vt, i));
                    if groups.iter().any(|(g, name, _)| *g == f && *name == t) {
                        continue;
                    }
                    let ours = |v: usize, list: &[String]| {
                        !centre(v) && formation_of[v] == f && type_of(list, v) == t
                    };
                    let group = TypeGroup {
                        vehicles: (0..n).filter(|&v| ours(v, vt)).collect(),
                        slots: (0..n).filter(|&s| ours(s, st)).collect(),
                    };
                    if group.vehicles.len() != group.slots.len() {
                        return Err(Error::setting(
                            "type",
                            format!(
                                "{t:?} in formation {}: {} vehicles but {} slots",
                                f + 1,
                                group.vehicles.len(),
                                group.slots.len()
                            ),
                            "as many slots of each type as vehicles in each formation",
                        ));
                    }
                    groups.push((f, t, group));
                }
                Ok(groups.into_iter().map(|(_, _, g)| g).collect())
            }
        }
    }
}
