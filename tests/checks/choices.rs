//! The settings a user picks by name (`m16ib_core::math::choice::Choice`): every
//! value has its own name, spelled as the command line and Python take it, and a
//! help line; a name reads back as its value.

use m16ib_core::jobs::dynamics::SampleRates;
use m16ib_core::kinematics::ik::TaskSelection;
use m16ib_core::kinematics::rates::RateMethod;
use m16ib_core::math::choice::Choice;

fn check<T: Choice + std::fmt::Debug>() {
    let mut seen = std::collections::BTreeSet::new();
    for &c in T::ALL {
        let name = c.name();
        assert!(seen.insert(name), "{name} names two values");
        assert!(!name.is_empty() && name.chars().all(|ch| ch.is_ascii_lowercase() || ch == '-'), "{name}");
        assert!(!c.about().is_empty() && !c.about().ends_with('.'), "{c:?}: {}", c.about());
        assert_eq!(T::from_name(name), Some(c));
    }
    assert_eq!(T::from_name("magic"), None);
}

#[test]
fn every_choice_has_its_own_name_and_help() {
    check::<RateMethod>();
    check::<SampleRates>();
    check::<TaskSelection>();
    // The names the manual and the report use.
    assert_eq!(SampleRates::Given.name(), "file");
    assert_eq!(TaskSelection::names(), "'none', 'along-tool-axis', 'normal-to-tool-axis' or 'full'");
}
