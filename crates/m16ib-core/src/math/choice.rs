//! The settings a user picks by name (`--rates backward`, `rates="backward"`):
//! each value's name and a line about it live with the enum, so that the
//! command line, its help and the Python package spell and explain them alike.

/// An enum whose values a user names.
pub trait Choice: Copy + PartialEq + Send + Sync + 'static {
    /// Every value, in the order the help lists them.
    const ALL: &'static [Self];

    /// The value's name, lower case with hyphens (`finite-difference`).
    fn name(self) -> &'static str;

    /// One line about the value, for the help.
    fn about(self) -> &'static str;

    /// The value named `name`.
    fn from_name(name: &str) -> Option<Self> {
        Self::ALL.iter().copied().find(|c| c.name() == name)
    }

    /// The names for a message: `'a', 'b' or 'c'`.
    fn names() -> String {
        let quoted: Vec<String> = Self::ALL.iter().map(|c| format!("'{}'", c.name())).collect();
        match quoted.split_last() {
            Some((last, [])) => last.clone(),
            Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
            None => String::new(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Choice;

    #[derive(Clone, Copy, Debug, PartialEq)]
    enum Two {
        A,
        B,
    }

    impl Choice for Two {
        const ALL: &'static [Two] = &[Two::A, Two::B];
        fn name(self) -> &'static str {
            match self {
                Two::A => "a",
                Two::B => "b-c",
            }
        }
        fn about(self) -> &'static str {
            ""
        }
    }

    #[test]
    fn names_read_back_and_list_as_a_sentence() {
        for &c in Two::ALL {
            assert_eq!(Two::from_name(c.name()), Some(c));
        }
        assert_eq!(Two::from_name("b_c"), None);
        assert_eq!(Two::names(), "'a' or 'b-c'");
    }
}
