//! Contact kinds: what an object in contact with the robot may do, declared from rules that the
//! validator itself knows how to check, and the table of the kinds a problem knows.
//!
//! The key decision: a contact kind is data, never code. A plugin that adds a new kind of
//! manipulation (a pull, a slide with the palm, a hook) declares its contact kind by combining
//! the rules below, and the validator checks plans against the declaration; no plugin code runs
//! when a plan is judged, so a primitive cannot grade its own plans. The kinds mopl ships are
//! instances of the same mechanism: [`ContactKind::free`] (no object), `push` (a straight
//! slide with the tool behind) and `hold` (attached to the tool).

use std::fmt;

use serde::{Deserialize, Serialize};

/// The contact kind in which the robot touches nothing: always the first of a [`ContactKinds`]
/// table.
pub const FREE: &str = "free";

/// Where the robot's tool must be relative to the object it touches, along the object's
/// motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Side {
    /// The tool's point nearest to the object lies behind the object's centre (it pushes).
    Behind,
    /// The tool's point nearest to the object lies ahead of the object's centre (it pulls).
    Ahead,
    /// Anywhere.
    Any,
}

/// How the object in contact may move.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Motion {
    /// It stays where it is (the robot may touch it, say to steady it).
    Still,
    /// It rests on one and the same support throughout and slides in that support's plane,
    /// keeping its height and orientation. With `straight`, it moves along the straight line
    /// from its position at the segment's start to its position at the segment's end, never
    /// back along it; each segment is then one slide of its own.
    Slides {
        /// Along one straight line per segment, never backwards.
        straight: bool,
    },
    /// It is fixed in the tool frame: its pose there stays the one it had when the attachment
    /// began (consecutive segments attaching the same object continue one attachment, so drift
    /// cannot add up over them). With `round_twist`, an object round about its own z axis
    /// (`Shape::is_round`) may turn about that axis in the hand: only a tilt counts as a slip.
    /// At a segment's end the object need not rest on a support.
    Attached {
        /// Whether a round object may twist about its own axis.
        round_twist: bool,
    },
}

/// When the tool must be within the validator's contact tolerance of the object.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum When {
    /// At every check point of the segment.
    Throughout,
    /// At the segment's start (an attachment is then kept by [`Motion::Attached`]).
    AtStart,
}

/// The tool touches the object: one of the robot's tool links lies within the validator's
/// `contact_tolerance` of it, on `side` of it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Touch {
    /// When the rule applies.
    pub when: When,
    /// Where the tool must be along the object's motion; checked only where the object moves.
    pub side: Side,
}

/// The rules for the one object a contact kind involves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct ObjectRules {
    /// How it may move.
    pub motion: Motion,
    /// Whether and where the tool must touch it.
    pub touch: Option<Touch>,
}

/// A declared contact kind: its name and, for a kind that involves an object, that object's
/// rules. During a segment of any kind the objects not in contact do not move, and the robot's
/// tool links may touch the object in contact (nothing else); at the segment's end every object
/// not attached rests on a support. Those rules hold for every kind.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct ContactKind {
    /// The name plan files, statistics and pictures use.
    pub name: String,
    /// The object's rules; `None` for a kind in which the robot touches nothing.
    pub object: Option<ObjectRules>,
}

impl ContactKind {
    /// The robot touches nothing and no object moves.
    pub fn free() -> ContactKind {
        ContactKind {
            name: FREE.into(),
            object: None,
        }
    }

    /// A kind involving one object under `rules`.
    pub fn with_object(name: impl Into<String>, rules: ObjectRules) -> ContactKind {
        ContactKind {
            name: name.into(),
            object: Some(rules),
        }
    }

    /// `push`: the object slides along one straight line on its support, the tool touching
    /// it from behind throughout.
    pub fn push() -> ContactKind {
        ContactKind::with_object(
            "push",
            ObjectRules {
                motion: Motion::Slides { straight: true },
                touch: Some(Touch {
                    when: When::Throughout,
                    side: Side::Behind,
                }),
            },
        )
    }

    /// `hold`: the object is rigidly attached to the tool from a start within the tool's reach
    /// (a round object may twist about its own axis).
    pub fn hold() -> ContactKind {
        ContactKind::with_object(
            "hold",
            ObjectRules {
                motion: Motion::Attached { round_twist: true },
                touch: Some(Touch {
                    when: When::AtStart,
                    side: Side::Any,
                }),
            },
        )
    }

    /// Whether the object in contact may move (a segment that moves no object is a transit).
    pub fn moves_object(&self) -> bool {
        self.object.is_some_and(|r| r.motion != Motion::Still)
    }

    /// Whether the object is attached to the tool.
    pub fn attaches(&self) -> bool {
        matches!(
            self.object,
            Some(ObjectRules {
                motion: Motion::Attached { .. },
                ..
            })
        )
    }

    /// Whether a segment of this kind continues the application of a previous segment in the
    /// same contact (same kind, same object), so that statistics count the run once: true
    /// unless each segment is a slide of its own along its own line.
    pub fn continues_across_segments(&self) -> bool {
        !matches!(
            self.object,
            Some(ObjectRules {
                motion: Motion::Slides { straight: true },
                ..
            })
        )
    }

    /// Checks the declaration: a name of lowercase letters, digits and `_` (plan files and
    /// reports name kinds by it).
    pub fn check(&self) -> Result<(), ContactKindError> {
        let ok = !self.name.is_empty()
            && self
                .name
                .chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_');
        if !ok {
            return Err(ContactKindError::BadName {
                name: self.name.clone(),
            });
        }
        Ok(())
    }
}

/// Why a table of contact kinds cannot be made.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum ContactKindError {
    /// A name plan files could not carry unambiguously.
    #[error("contact kind name `{name}` must be non-empty lowercase letters, digits and `_` only")]
    BadName {
        /// The name.
        name: String,
    },
    /// Two kinds under one name.
    #[error("contact kind `{name}` is declared twice")]
    Duplicate {
        /// The name.
        name: String,
    },
    /// `free` declared with rules for an object.
    #[error(
        "contact kind `free` is the kind in which the robot touches nothing; it takes no object rules"
    )]
    FreeWithObject,
    /// More kinds than a [`ContactKindId`] can number.
    #[error("{count} contact kinds, at most {max}")]
    TooMany {
        /// How many were given.
        count: usize,
        /// The most a table holds.
        max: usize,
    },
}

/// The index of a contact kind in its problem's [`ContactKinds`] table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ContactKindId(u16);

impl ContactKindId {
    /// [`FREE`], first in every table.
    pub const FREE: ContactKindId = ContactKindId(0);

    /// The position in the table.
    pub fn index(self) -> usize {
        usize::from(self.0)
    }
}

/// The contact kinds one problem knows, [`ContactKind::free`] first, the others in the order
/// given. Segments name their kind by [`ContactKindId`]; plan files by name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ContactKinds {
    kinds: Vec<ContactKind>,
}

impl Default for ContactKinds {
    /// Only `free`.
    fn default() -> Self {
        ContactKinds {
            kinds: vec![ContactKind::free()],
        }
    }
}

impl ContactKinds {
    /// A table of `free` and `kinds` (which may list `free` itself, without object rules).
    pub fn new(kinds: impl IntoIterator<Item = ContactKind>) -> Result<Self, ContactKindError> {
        let mut table = ContactKinds::default();
        for k in kinds {
            k.check()?;
            if k.name == FREE {
                if k.object.is_some() {
                    return Err(ContactKindError::FreeWithObject);
                }
                continue;
            }
            if table.id(&k.name).is_some() {
                return Err(ContactKindError::Duplicate { name: k.name });
            }
            table.kinds.push(k);
        }
        let max = usize::from(u16::MAX);
        if table.kinds.len() > max {
            return Err(ContactKindError::TooMany {
                count: table.kinds.len(),
                max,
            });
        }
        Ok(table)
    }

    /// The id of the kind named `name`.
    pub fn id(&self, name: &str) -> Option<ContactKindId> {
        self.kinds
            .iter()
            .position(|k| k.name == name)
            .map(|i| ContactKindId(i as u16))
    }

    /// The kind of `id`; `None` for an id of another table.
    pub fn get(&self, id: ContactKindId) -> Option<&ContactKind> {
        self.kinds.get(id.index())
    }

    /// The kind of `id`.
    ///
    /// # Panics
    ///
    /// When `id` belongs to a larger table.
    pub fn kind(&self, id: ContactKindId) -> &ContactKind {
        &self.kinds[id.index()]
    }

    /// The name of `id`'s kind (`?` for an id of another table).
    pub fn name(&self, id: ContactKindId) -> &str {
        self.get(id).map_or("?", |k| k.name.as_str())
    }

    /// Every kind with its id, `free` first.
    pub fn iter(&self) -> impl Iterator<Item = (ContactKindId, &ContactKind)> {
        self.kinds
            .iter()
            .enumerate()
            .map(|(i, k)| (ContactKindId(i as u16), k))
    }

    /// The names, `free` first.
    pub fn names(&self) -> Vec<&str> {
        self.kinds.iter().map(|k| k.name.as_str()).collect()
    }

    /// Number of kinds (at least 1: `free`).
    pub fn len(&self) -> usize {
        self.kinds.len()
    }

    /// Never true: `free` is always there.
    pub fn is_empty(&self) -> bool {
        false
    }
}

/// The contact state of a segment: a kind of its problem's table and, for a kind that involves
/// one, the object in contact.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Contact {
    /// The kind.
    pub kind: ContactKindId,
    /// The object in contact; `None` for a kind without object rules.
    pub object: Option<usize>,
}

impl Contact {
    /// The robot touches nothing.
    pub const FREE: Contact = Contact {
        kind: ContactKindId::FREE,
        object: None,
    };

    /// Contact of kind `kind` with `object`.
    pub fn with(kind: ContactKindId, object: usize) -> Contact {
        Contact {
            kind,
            object: Some(object),
        }
    }

    /// True for [`Contact::FREE`].
    pub fn is_free(&self) -> bool {
        *self == Contact::FREE
    }

    /// The contact as words, with the kinds of `kinds` and the object names of `objects`
    /// (`free`, `push package3`).
    pub fn describe<'a>(
        &'a self,
        kinds: &'a ContactKinds,
        objects: &'a [String],
    ) -> impl fmt::Display + 'a {
        Described {
            contact: self,
            kinds,
            objects,
        }
    }
}

struct Described<'a> {
    contact: &'a Contact,
    kinds: &'a ContactKinds,
    objects: &'a [String],
}

impl fmt::Display for Described<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.kinds.name(self.contact.kind))?;
        if let Some(o) = self.contact.object {
            let name = self.objects.get(o).map_or("?", String::as_str);
            write!(f, " {name}")?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn free_comes_first_and_names_resolve() {
        let t = ContactKinds::new([ContactKind::push(), ContactKind::hold()]).unwrap();
        assert_eq!(t.names(), ["free", "push", "hold"]);
        assert_eq!(t.id("free"), Some(ContactKindId::FREE));
        let hold = t.id("hold").unwrap();
        assert_eq!(t.kind(hold), &ContactKind::hold());
        assert_eq!(t.id("tow"), None);
        assert_eq!(t.name(ContactKindId(7)), "?");
    }

    #[test]
    fn bad_tables_are_refused() {
        assert_eq!(
            ContactKinds::new([ContactKind::push(), ContactKind::push()]),
            Err(ContactKindError::Duplicate {
                name: "push".into()
            })
        );
        let bad = ContactKind {
            name: "Tow Hard".into(),
            ..ContactKind::push()
        };
        assert!(matches!(
            ContactKinds::new([bad]),
            Err(ContactKindError::BadName { .. })
        ));
        let free_with_object = ContactKind {
            name: FREE.into(),
            ..ContactKind::hold()
        };
        assert_eq!(
            ContactKinds::new([free_with_object]),
            Err(ContactKindError::FreeWithObject)
        );
        assert_eq!(ContactKinds::new([ContactKind::free()]).unwrap().len(), 1);
    }

    #[test]
    fn properties_follow_from_the_rules() {
        let (free, push, hold) = (
            ContactKind::free(),
            ContactKind::push(),
            ContactKind::hold(),
        );
        assert!(!free.moves_object() && push.moves_object() && hold.moves_object());
        assert!(hold.attaches() && !push.attaches() && !free.attaches());
        assert!(free.continues_across_segments() && hold.continues_across_segments());
        assert!(!push.continues_across_segments());
        let still = ContactKind::with_object(
            "steady",
            ObjectRules {
                motion: Motion::Still,
                touch: None,
            },
        );
        assert!(!still.moves_object());
    }

    #[test]
    fn contacts_describe_themselves() {
        let t = ContactKinds::new([ContactKind::push()]).unwrap();
        let names = vec!["can".to_string()];
        let c = Contact::with(t.id("push").unwrap(), 0);
        assert_eq!(c.describe(&t, &names).to_string(), "push can");
        assert_eq!(Contact::FREE.describe(&t, &names).to_string(), "free");
        assert!(Contact::FREE.is_free() && !c.is_free());
    }
}
