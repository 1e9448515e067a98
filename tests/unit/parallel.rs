//! The unit tests of `vdyn::parallel` (src/parallel.rs).

use vdyn::parallel::*;

#[test]
fn results_keep_the_item_order_for_any_number_of_threads() {
    let items: Vec<u64> = (0..50).collect();
    let serial = map_in_order(&items, 1, |x| x * x);
    for jobs in [2, 3, 8, 100] {
        assert_eq!(map_in_order(&items, jobs, |x| x * x), serial);
    }
    assert!(map_in_order(&[] as &[u64], 4, |x| *x).is_empty());
}

#[test]
fn a_panicking_item_gives_none_and_the_others_finish() {
    let items: Vec<u64> = (0..10).collect();
    let r = map_in_order(&items, 2, |x| {
        assert!(*x != 3, "item 3 fails");
        x + 1
    });
    assert_eq!(r[3], None);
    for (i, v) in r.iter().enumerate().filter(|(i, _)| *i != 3) {
        assert_eq!(*v, Some(i as u64 + 1));
    }
}
